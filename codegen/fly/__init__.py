"""Flying the generated loop on an ArduSub vehicle (docs/fly.md): commands to PWM, the safety
supervisor, the simulated vehicle behind MAVLink, the companion-side bridge and the maker's
thrust tables (``thrust_table``, docs/thrust-tables.md)."""
