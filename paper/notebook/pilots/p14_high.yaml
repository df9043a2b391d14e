train: {process_noise_torso_n: 20.0, process_noise_foot_n: 10.0, touchdown_impulse_ns: 0.5}
