"""The motion core: skeletons, motions, kinematics, resampling, profiles."""
