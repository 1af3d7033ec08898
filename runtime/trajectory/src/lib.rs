//! Joint and Cartesian trajectories, velocity profiles and blending; knows nothing of IRL
