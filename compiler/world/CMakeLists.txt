rsc_stage_library(rsc_world rsc_lang urdfdom::urdfdom_model assimp::assimp Eigen3::Eigen fcl Threads::Threads)
