// SUNDIALS CVODE (BDF, variable order, Newton iteration with a dense direct linear solver and CVODE's
// difference-quotient Jacobian) as an adaptive stepper of the one integration loop in simulator.cpp:
// one CVode(CV_ONE_STEP) call per step, dense output by CVodeGetDky, breakpoints as stop times.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "stepper.hpp"
#include "trackdyn/solver/cost.hpp"

namespace trackdyn::sim {

namespace detail {

namespace {

// CVODE's name of a return flag; the library allocates it and the caller frees it.
std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string out = name ? name : "unknown flag";
  std::free(name);
  return out;
}
class CvodeStepper final : public Stepper {
 public:
  CvodeStepper(const IntegratorOptions& o, const Model& m, ModelData& d, const int& mode, long& count, std::size_t n)
      : opt_(o), model_(m), data_(d), mode_(mode), count_(count), n_(static_cast<sunindextype>(n)), cur_(n) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    y_ = N_VNew_Serial(n_, ctx_);
    tmp_ = N_VNew_Serial(n_, ctx_);
    mem_ = CVodeCreate(CV_BDF, ctx_);
    if (!y_ || !tmp_ || !mem_) throw std::runtime_error("CVODE allocation failed");
  }
  ~CvodeStepper() override {
    if (mem_) CVodeFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (a_) SUNMatDestroy(a_);
    if (y_) N_VDestroy(y_);
    if (tmp_) N_VDestroy(tmp_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  CvodeStepper(const CvodeStepper&) = delete;
  CvodeStepper& operator=(const CvodeStepper&) = delete;

  void initialize(const State& x, double t, double dt) override {
    std::copy(x.begin(), x.end(), N_VGetArrayPointer(y_));
    if (!initialised_) {
      check(CVodeInit(mem_, &CvodeStepper::rhs, t, y_), "CVodeInit");
      check(CVodeSStolerances(mem_, opt_.relative_tolerance, opt_.absolute_tolerance), "CVodeSStolerances");
      // Dense: n^2 doubles. A state this large (a fine shear-cell grid) is refused, not allocated.
      if (static_cast<double>(n_) * static_cast<double>(n_) * 8.0 > kMaxIntegratorMemoryBytes)
        throw std::runtime_error("a dense Jacobian of " + std::to_string(n_) + " states needs more than 2 GB");
      a_ = SUNDenseMatrix(n_, n_, ctx_);
      ls_ = a_ ? SUNLinSol_Dense(y_, a_, ctx_) : nullptr;
      if (!a_ || !ls_) throw std::runtime_error("CVODE dense matrix allocation failed");
      check(CVodeSetLinearSolver(mem_, ls_, a_), "CVodeSetLinearSolver");
      check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
      check(CVodeSetMaxStep(mem_, opt_.max_step_s), "CVodeSetMaxStep");
      check(CVodeSetMaxNumSteps(mem_, 100000), "CVodeSetMaxNumSteps");
      initialised_ = true;
    } else {
      check(CVodeReInit(mem_, t, y_), "CVodeReInit");
      // A stop time set before may lie behind t now (integrate.method auto: dopri5 stepped past it), and
      // SUNDIALS 6.4 has no call to clear it: move it out of the way.
      check(CVodeSetStopTime(mem_, t + 1e30), "CVodeSetStopTime");
    }
    check(CVodeSetInitStep(mem_, dt), "CVodeSetInitStep");
    t_ = t;
    cur_ = x;
    stop_ = std::numeric_limits<double>::infinity();
  }
  void set_stop_time(double t_stop) override {
    if (t_stop != stop_ && std::isfinite(t_stop) && t_stop > t_) {
      check(CVodeSetStopTime(mem_, t_stop), "CVodeSetStopTime");
      stop_ = t_stop;
    }
  }
  double step() override {
    double tret = t_;
    const int flag = CVode(mem_, t_ + 1e6, y_, &tret, CV_ONE_STEP);
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    if (flag < 0) throw std::runtime_error("CVode: " + flag_name(flag));
    t_ = tret;
    const double* p = N_VGetArrayPointer(y_);
    cur_.assign(p, p + n_);
    double h = 0.0;
    CVodeGetCurrentStep(mem_, &h);
    next_ = h;
    return tret;
  }
  void state_at(double t, State& out) override {
    out.resize(static_cast<std::size_t>(n_));
    if (t >= t_) {
      out = cur_;
      return;
    }
    if (CVodeGetDky(mem_, t, 0, tmp_) != CV_SUCCESS) throw std::runtime_error("CVodeGetDky outside the last step");
    const double* p = N_VGetArrayPointer(tmp_);
    std::copy(p, p + n_, out.begin());
  }
  const State& current_state() override { return cur_; }
  double suggested_step() const override { return next_ > 0.0 ? next_ : opt_.max_step_s; }
  const char* method() const override { return "cvode"; }

 private:
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<CvodeStepper*>(user);
    try {
      ++self->count_;
      const std::span<const double> x(N_VGetArrayPointer(y), static_cast<std::size_t>(self->n_));
      const std::span<double> dx(N_VGetArrayPointer(ydot), static_cast<std::size_t>(self->n_));
      self->model_.derivatives(t, x, self->mode_, self->data_, dx);
      for (double v : dx)
        if (!std::isfinite(v)) return 1;  // recoverable: CVODE retries with a smaller step
      return 0;
    } catch (...) {  // no exception may cross the C library
      self->error_ = std::current_exception();
      return -1;
    }
  }
  static void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(std::string(what) + " failed: " + flag_name(flag));
  }

  const IntegratorOptions& opt_;
  const Model& model_;
  ModelData& data_;
  const int& mode_;
  long& count_;
  sunindextype n_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr, tmp_ = nullptr;
  SUNMatrix a_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  void* mem_ = nullptr;
  bool initialised_ = false;
  double t_ = 0.0, stop_ = 0.0, next_ = 0.0;
  State cur_;
  std::exception_ptr error_;
};
}  // namespace

std::unique_ptr<Stepper> make_cvode_stepper(const IntegratorOptions& o, const Model& m, ModelData& d, const int& mode,
                                            long& rhs_count, std::size_t n) {
  return std::make_unique<CvodeStepper>(o, m, d, mode, rhs_count, n);
}

}  // namespace detail
}  // namespace trackdyn::sim
