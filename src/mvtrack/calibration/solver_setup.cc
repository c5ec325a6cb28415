#include "mvtrack/calibration/solver_setup.h"

#include <cmath>

namespace mvtrack {

ceres::Solver::Options CalibrationSolverOptions(const CalibrationOptions& options,
                                                ceres::LinearSolverType linear_solver) {
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = linear_solver;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.logging_type = ceres::SILENT;
  return solver_options;
}

bool SolveCalibrationProblem(const ceres::Solver::Options& solver_options, ceres::Problem* problem,
                             ceres::Solver::Summary* summary) {
  ceres::Solve(solver_options, problem, summary);
  return summary->IsSolutionUsable() && std::isfinite(summary->final_cost);
}

ceres::LossFunction* MakeRobustLoss(const CalibrationOptions& options) {
  if (options.robust_loss == "huber") return new ceres::HuberLoss(options.robust_loss_scale_px);
  if (options.robust_loss == "cauchy") return new ceres::CauchyLoss(options.robust_loss_scale_px);
  return nullptr;
}

}  // namespace mvtrack
