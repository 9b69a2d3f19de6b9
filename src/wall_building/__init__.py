"""wall_building: autonomous cooperative wall building by a team of UAVs (MBZIRC 2020 Ch. 2)."""
