//! The IR virtual machine, robot hosts and the simulated world
