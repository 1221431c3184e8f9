# Deployment material: Fast DDS XML profiles, service sets, systemd units, security.
