//! Robot models, kinematics and dynamics; the API for user algorithms; knows nothing of IRL
