Header header
Reference reference
