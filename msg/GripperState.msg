Header header
bool magnet_on
bool[2] hall              # the Hall sensors of the two magnets
bool gripping             # both Hall sensors see a plate
