# calibration: pure math on data (fits, correlations, inversion). Ceres and NLopt
# are on its link line for the power-law fit and the inversion to come.
add_library(dca_calibration linear_fit.cpp power_law_fit.cpp correlations.cpp lab_curve.cpp
            inversion.cpp)
target_include_directories(dca_calibration PUBLIC ${DCA_INCLUDE_DIRS})
target_link_libraries(dca_calibration PUBLIC Eigen3::Eigen Ceres::ceres ${DCA_NLOPT_TARGET})
