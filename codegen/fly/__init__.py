"""Flying the generated loop on an ArduSub vehicle (docs/fly.md): commands to PWM, the safety
supervisor, the simulated vehicle behind MAVLink and the companion-side bridge."""
