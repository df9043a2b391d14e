train: {process_noise_torso_n: 10.0, process_noise_foot_n: 5.0, touchdown_impulse_ns: 0.25}
