# control_manager/mass_estimate: total mass the controller currently lifts [kg]
Header header
float64 mass
float64 nominal_mass      # UAV alone [kg]
