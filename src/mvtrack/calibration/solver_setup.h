#pragma once
// The Ceres set-up every calibration solve shares (the joint pose solve, the per-camera PnP
// refinement, the multi-trial intrinsics refinement): Levenberg-Marquardt with the iteration
// limit and cost tolerance of the `calibration:` options, silent, and the robust loss they
// name. Internal to the calibration module.

#include <ceres/ceres.h>

#include "mvtrack/calibration/calibration_options.h"

namespace mvtrack {

// Solver options for `linear_solver` (DENSE_QR for a few cameras, SPARSE_NORMAL_CHOLESKY for
// many trials at once).
ceres::Solver::Options CalibrationSolverOptions(const CalibrationOptions& options,
                                                ceres::LinearSolverType linear_solver);

// ceres::Solve; true when the solution is usable (Ceres says so and the cost is finite).
bool SolveCalibrationProblem(const ceres::Solver::Options& solver_options, ceres::Problem* problem,
                             ceres::Solver::Summary* summary);

// The robust loss of `options.robust_loss` at `robust_loss_scale_px` (a new object the problem
// takes ownership of), or nullptr for "none".
ceres::LossFunction* MakeRobustLoss(const CalibrationOptions& options);

}  // namespace mvtrack
