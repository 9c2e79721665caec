#include "rheometer/wall_servo.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <sstream>

#include "core/errors.hpp"

namespace granrheo::rheometer {

namespace {

// Parameters of one step's linearised ODE, read by the right-hand side.
struct StepProblem {
  double mass, load, damping;   // M_w, P A, c
  LayerResponse layer;
  double z0 = 0.0, v0 = 0.0;    // state where F_held was evaluated
  bool use_layer = true;

  /// z'' at displacement u = z - z0 from the start of the step and velocity v.
  double acceleration(double u, double v) const {
    double f = layer.force - load - damping * v;
    if (use_layer) f -= layer.stiffness * u + layer.damping * (v - v0);
    return f / mass;
  }
};

int right_hand_side(sunrealtype, N_Vector y, N_Vector dy, void* data) {
  const auto& s = *static_cast<const StepProblem*>(data);
  const double* q = N_VGetArrayPointer(y);
  double* dq = N_VGetArrayPointer(dy);
  dq[0] = q[1];
  dq[1] = s.acceleration(q[0], q[1]);
  return 0;
}

// d(z', z'')/d(z, z') of the linearised ODE.
int jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  const auto& s = *static_cast<const StepProblem*>(data);
  const double k = s.use_layer ? s.layer.stiffness : 0.0;
  const double c = s.damping + (s.use_layer ? s.layer.damping : 0.0);
  SM_ELEMENT_D(J, 0, 0) = 0.0;
  SM_ELEMENT_D(J, 0, 1) = 1.0;
  SM_ELEMENT_D(J, 1, 0) = -k / s.mass;
  SM_ELEMENT_D(J, 1, 1) = -c / s.mass;
  return 0;
}

void check(int flag, const char* what) {
  if (flag >= 0) return;
  std::ostringstream msg;
  msg << "wall servo: SUNDIALS " << what << " failed with flag " << flag;
  throw SimulationError(msg.str());
}

}  // namespace

struct WallServo::Cvode {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear = nullptr;
  SUNNonlinearSolver fixed_point = nullptr;
  void* memory = nullptr;
  StepProblem problem{};
  bool initialised = false;

  ~Cvode() {
    if (memory) CVodeFree(&memory);
    if (linear) SUNLinSolFree(linear);
    if (fixed_point) SUNNonlinSolFree(fixed_point);
    if (matrix) SUNMatDestroy(matrix);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }
};

WallServo::WallServo(ServoIntegrator integrator, double mass, double load, double damping,
                     double z, double v, double rtol, double length_scale, bool use_layer_response)
    : integrator_(integrator), mass_(mass), load_(load), damping_(damping),
      use_layer_(use_layer_response), z_(z), v_(v), rtol_(rtol), length_scale_(length_scale) {
  require(length_scale > 0.0, "servo length scale", length_scale, "> 0 m");
  require(mass > 0.0, "plate mass", mass, "> 0 kg");
  require(damping >= 0.0, "plate damping", damping, ">= 0 N s/m");
  if (integrator == ServoIntegrator::explicit_verlet) return;
  cvode_ = std::make_unique<Cvode>();
  Cvode& c = *cvode_;
  check(SUNContext_Create(nullptr, &c.context), "SUNContext_Create");
  c.y = N_VNew_Serial(2, c.context);
  c.memory = CVodeCreate(integrator == ServoIntegrator::bdf ? CV_BDF : CV_ADAMS, c.context);
  if (!c.y || !c.memory) throw SimulationError("wall servo: SUNDIALS could not allocate CVODE");
  double* q = N_VGetArrayPointer(c.y);
  q[0] = 0.0, q[1] = v;
  check(CVodeInit(c.memory, right_hand_side, 0.0, c.y), "CVodeInit");
  check(CVodeSetUserData(c.memory, &c.problem), "CVodeSetUserData");
  check(CVodeSetMaxNumSteps(c.memory, 100000), "CVodeSetMaxNumSteps");
  if (integrator == ServoIntegrator::bdf) {
    c.matrix = SUNDenseMatrix(2, 2, c.context);
    c.linear = SUNLinSol_Dense(c.y, c.matrix, c.context);
    check(CVodeSetLinearSolver(c.memory, c.linear, c.matrix), "CVodeSetLinearSolver");
    check(CVodeSetJacFn(c.memory, jacobian), "CVodeSetJacFn");
  } else {
    // Adams with fixed-point iteration: the non-stiff choice, cheap while the servo is soft.
    c.fixed_point = SUNNonlinSol_FixedPoint(c.y, 0, c.context);
    check(CVodeSetNonlinearSolver(c.memory, c.fixed_point), "CVodeSetNonlinearSolver");
  }
  c.initialised = true;
}

WallServo::~WallServo() = default;

void WallServo::advance(double dt, const LayerResponse& layer) {
  StepProblem s{mass_, load_, damping_, layer, z_, v_, use_layer_};
  if (integrator_ == ServoIntegrator::explicit_verlet) {
    // Leapfrog with the held force (what a plate moved by LAMMPS fix aveforce + nve does);
    // v_ is the half-step velocity.
    v_ += dt * (layer.force - load_ - damping_ * v_) / mass_;
    z_ += dt * v_;
    ++evaluations_;
  } else {
    Cvode& c = *cvode_;
    c.problem = s;
    double* q = N_VGetArrayPointer(c.y);
    q[0] = 0.0, q[1] = v_;  // the state is the displacement within the step and the velocity
    // The held force jumps at every DEM step: restart the multistep method each step.
    check(CVodeReInit(c.memory, 0.0, c.y), "CVodeReInit");
    // Tolerances: relative to the step's own displacement and velocity; absolute floors of
    // rtol times the length scale (an overlap) and that over dt.
    const double atol_u = rtol_ * length_scale_;
    N_Vector atol = N_VClone(c.y);
    double* a = N_VGetArrayPointer(atol);
    a[0] = atol_u, a[1] = atol_u / dt;
    check(CVodeSVtolerances(c.memory, rtol_, atol), "CVodeSVtolerances");
    N_VDestroy(atol);
    check(CVodeSetInitStep(c.memory, dt), "CVodeSetInitStep");
    check(CVodeSetStopTime(c.memory, dt), "CVodeSetStopTime");
    sunrealtype t = 0.0;
    check(CVode(c.memory, dt, c.y, &t, CV_NORMAL), "CVode");
    z_ += q[0], v_ = q[1];
    long n = 0;
    CVodeGetNumRhsEvals(c.memory, &n);  // counters restart with CVodeReInit
    evaluations_ += n;
  }
  if (!std::isfinite(z_) || !std::isfinite(v_)) {
    std::ostringstream msg;
    msg << "wall servo: the top plate's state is no longer finite (z = " << z_ << " m, v = " << v_
        << " m/s); the servo is unstable for this plate mass and layer stiffness: use "
           "drive.servo.integrator = \"bdf\" or a larger drive.servo.mass_ratio";
    throw SimulationError(msg.str());
  }
}

long WallServo::rhs_evaluations() const { return evaluations_; }

}  // namespace granrheo::rheometer
