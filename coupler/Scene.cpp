#include "coupler/Scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "coupler/ParticleMeshOperators.hpp"
#include "coupler/PrescribedMotion.hpp"
#include "coupler/RigidityAssembly.hpp"
#include "fluid/FluidSolver.hpp"
#include "fluid/Rheology.hpp"
#include "particles/CollisionForces.hpp"
#include "particles/CollisionModel.hpp"
#include "particles/DryDynamics.hpp"
#include "particles/MakeShape.hpp"
#include "particles/NonsmoothContact.hpp"
#include "particles/ParticleIntegrator.hpp"
#include "particles/ParticleSystem.hpp"

namespace dlm::coupler {

namespace {

/// Adds the wall time of its scope to one sub-step's entry.
class ScopedTimer {
 public:
  explicit ScopedTimer(SubstepTime& entry) : entry_(entry), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    entry_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    ++entry_.calls;
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  SubstepTime& entry_;
  std::chrono::steady_clock::time_point t0_;
};

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

Eigen::Matrix2d rotation(double theta) {
  Eigen::Matrix2d r;
  r << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  return r;
}

}  // namespace

/// Held coupling: the responses of the Stokes sub-step to unit rigid modes of the free bodies'
/// held nodes (FluidSolver::solve_held_response), column 3 i + j for free body i and mode j
/// (x, y, rotation), and the Jacobian of the held nodes' net loads on them, for one held set
/// (the node list and the inertia coefficient of Eq. 28 they were computed with).
struct Scene::FreeHold {
  std::vector<int> nodes;
  double inertia = 0.0;
  Eigen::Matrix2Xd centres;  // the bodies' positions and angles then
  Eigen::VectorXd angles;
  Eigen::Matrix2Xd x_n;  // X^n and theta^n of this step, where the free bodies are held
  Eigen::VectorXd theta_n;
  std::vector<fluid::FluidSolver::HeldResponse> responses;
  Eigen::PartialPivLU<Eigen::MatrixXd> jacobian;
  long response_solves = 0;
  long response_iterations = 0;
};

Scene::Scene(const SceneOptions& o) : options_(o), time_(o.time.start), modules_(plan_scene(o)) {
  if (!o.fluid && !o.particles) throw std::invalid_argument("a scene needs a fluid or particles");
  if (o.fluid && o.particles && o.fluid->periodic != o.particles->periodic)
    throw std::invalid_argument("the fluid and the particles must have the same periodic sides");
  if (o.particles) {
    particles_ = std::make_unique<particles::ParticleSystem>(*o.particles);
    hydro_load_ = Eigen::Matrix3Xd::Zero(3, particles_->n_bodies());
  }
  if (o.fluid) {
    fluid::FluidOptions f = *o.fluid;
    if (o.balance_weight && (f.periodic[0] || f.periodic[1])) {
      // No net external force along a periodic direction (SceneOptions::balance_weight): the
      // fluid's weight rho_f g lx ly and the free bodies' excess weights on their particle
      // meshes (the discrete weight of Eq. 30) against a uniform body force on the fluid.
      double excess = 0.0;  // sum_k (rho_k - rho_f) A_k / (rho_f lx ly)
      if (particles_)
        for (int k = 0; k < particles_->n_bodies(); ++k)
          if (!particles_->prescribed(k))
            excess += (particles_->densities()[k] - f.density) * particles_->mesh(k).area();
      excess /= f.density * f.lx * f.ly;
      for (int a = 0; a < 2; ++a)
        if (f.periodic[a]) balancing_force_[a] = -f.gravity[a] * (1.0 + excess);
      f.body_force[0] += balancing_force_[0];
      f.body_force[1] += balancing_force_[1];
    }
    fluid_ = std::make_unique<fluid::FluidSolver>(f, o.time.dt);
  }
  if (particles_ && !fluid_) dry_ = std::make_unique<particles::DryDynamics>(*particles_);
  if (particles_ && fluid_) {
    collision_model_ = particles::make_collision_model(o.particles->collision);
    collision_forces_ = std::make_unique<particles::CollisionForces>(*particles_, *collision_model_,
                                                                     particles_->n_bodies() > 1);
    integrator_ = particles::make_particle_integrator(o.particles->integrator);
    rigidity_ = make_rigidity_solver(o.rigidity);
    traction_share_ = traction_shares(o);
    traction_ = *std::max_element(traction_share_.begin(), traction_share_.end()) > 0.0;
    if (holds_free_bodies(o)) free_hold_ = std::make_unique<FreeHold>();
    if (traction_)
      for (int k = 0; k < particles_->n_bodies(); ++k)
        boundary_mass_.push_back(
            boundary_mass_matrix(particles_->mesh(k).nodes, particles_->mesh(k).triangles));
    for (int k = 0; k < particles_->n_bodies(); ++k)  // U^0 of a modulated prescribed body
      if (particles_->prescribed(k)) {
        const Eigen::Vector3d xi = particles_->prescribed_velocity(k, o.time.start);
        particles_->velocities().col(k) = xi.head<2>();
        particles_->angular_velocities()[k] = xi[2];
      }
    u_prev_ = particles_->velocities();
    omega_prev_ = particles_->angular_velocities();
    impose_initial_rigid_motion();
    hold_momentum_ = o.balance_weight && o.fluid->periodic[0] && o.fluid->periodic[1] &&
                     (o.fluid->gravity[0] != 0.0 || o.fluid->gravity[1] != 0.0) &&
                     !particles_->any_prescribed();
    if (hold_momentum_) initial_momentum_ = mixture_momentum();
    energy_guard_ = EnergyGuard(o, mechanical_energy(), particles_->densities().maxCoeff());
  }
}

double Scene::mechanical_energy() const {
  return coupler::mechanical_energy(options_, *fluid_, *particles_);
}

Scene::~Scene() = default;

long Scene::held_response_solves() const {
  return free_hold_ ? free_hold_->response_solves : 0;
}

long Scene::held_response_iterations() const {
  return free_hold_ ? free_hold_->response_iterations : 0;
}

SceneState Scene::state() const {
  SceneState s;
  s.step = step_;
  s.time = time_;
  if (fluid_) s.fluid = fluid_->state();
  if (particles_) {
    s.x = particles_->positions();
    s.u = particles_->velocities();
    s.theta = particles_->angles();
    s.omega = particles_->angular_velocities();
    s.u_prev = u_prev_;
    s.omega_prev = omega_prev_;
    s.first_step = first_step_;
    s.energy_reference = energy_guard_.reference();
  }
  if (dry_) {
    const auto d = dry_->state();
    s.dry_time = d.time;
    s.dry_step = d.step;
    s.dry_initial_energy = d.initial_energy;
  }
  if (const auto* m = impulse_model()) s.contact_impulses = m->warm_start();
  if (particles_) s.hydrodynamic_loads = hydro_load_;
  return s;
}

const particles::NonsmoothContact* Scene::impulse_model() const {
  if (collision_model_) return collision_model_->nonsmooth();
  if (dry_) return dry_->collision_model().nonsmooth();
  return nullptr;
}

void Scene::set_state(const SceneState& s) {
  if (particles_) {
    const Eigen::Index n = particles_->n_bodies();
    if (s.x.cols() != n || s.u.cols() != n || s.theta.size() != n || s.omega.size() != n)
      throw std::invalid_argument("Scene::set_state: the state has " + std::to_string(s.x.cols()) +
                                  " bodies, the scene " + std::to_string(n));
    particles_->positions() = s.x;
    particles_->velocities() = s.u;
    particles_->angles() = s.theta;
    particles_->angular_velocities() = s.omega;
    u_prev_ = s.u_prev.cols() == n ? s.u_prev : s.u;
    omega_prev_ = s.omega_prev.size() == n ? s.omega_prev : s.omega;
    first_step_ = s.first_step;
    if (fluid_) energy_guard_.set_reference(s.energy_reference);
    // Output only: a checkpoint written before the loads existed restarts with zeros.
    hydro_load_ =
        s.hydrodynamic_loads.cols() == n ? s.hydrodynamic_loads : Eigen::Matrix3Xd::Zero(3, n);
  }
  if (fluid_) fluid_->set_state(s.fluid);
  if (dry_) dry_->set_state({s.dry_time, s.dry_step, s.dry_initial_energy});
  if (const auto* m = impulse_model()) m->set_warm_start(s.contact_impulses);
  step_ = s.step;
  time_ = s.time;
}

Eigen::Matrix2Xd Scene::body_nodes(int k) const {
  const auto& mesh = particles_->mesh(k);
  return (rotation(particles_->angles()[k]) * mesh.nodes).colwise() +
         Eigen::Vector2d(particles_->positions().col(k));
}

template <class F>
void Scene::for_each_node_inside(int k, F&& fn) const {
  for_each_node_inside(k, particles_->positions().col(k), particles_->angles()[k], fn);
}

template <class F>
void Scene::for_each_node_inside(int k, const Eigen::Vector2d& x, double theta, F&& fn) const {
  // The nodes (i, j) around the body's centre, where they are: along a periodic direction
  // the centre is wrapped into the domain and i, j may leave [0, nx] (node_id wraps them).
  const auto& mesh = fluid_->mesh();
  const auto w = mesh.wrap(x.x(), x.y());
  const Eigen::Vector2d c(w[0], w[1]);
  const double r = particles_->bounding_radii()[k];
  const Eigen::Matrix2d back = rotation(-theta);
  const bool px = mesh.periodic(0), py = mesh.periodic(1);
  const int i0 = px ? static_cast<int>(std::floor((c.x() - r) / mesh.h()))
                    : std::max(0, static_cast<int>((c.x() - r) / mesh.h()));
  const int i1 = px ? static_cast<int>(std::floor((c.x() + r) / mesh.h())) + 1
                    : std::min(mesh.nx(), static_cast<int>((c.x() + r) / mesh.h()) + 1);
  const int j0 = py ? static_cast<int>(std::floor((c.y() - r) / mesh.h()))
                    : std::max(0, static_cast<int>((c.y() - r) / mesh.h()));
  const int j1 = py ? static_cast<int>(std::floor((c.y() + r) / mesh.h())) + 1
                    : std::min(mesh.ny(), static_cast<int>((c.y() + r) / mesh.h()) + 1);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const int id = mesh.node_id(i, j);
      if (mesh.on_boundary(id)) continue;
      const Eigen::Vector2d rel(i * mesh.h() - c.x(), j * mesh.h() - c.y());
      if (particles_->shape(k).signed_distance(back * rel) < 0.0) fn(id, rel);
    }
}

void Scene::impose_initial_rigid_motion() {
  // u_0 must satisfy Eq. 10 in P(0) (seed Section 2.1): fluid nodes inside a body take its rigid
  // velocity U + omega x r. A scene of bodies at rest changes nothing.
  auto& ux = fluid_->velocity_x();
  auto& uy = fluid_->velocity_y();
  for (int k = 0; k < particles_->n_bodies(); ++k) {
    const Eigen::Vector2d u = particles_->velocities().col(k);
    const double w = particles_->angular_velocities()[k];
    if (u.norm() == 0.0 && w == 0.0) continue;
    for_each_node_inside(k, [&](int id, const Eigen::Vector2d& rel) {
      ux[id] = u.x() - w * rel.y();
      uy[id] = u.y() + w * rel.x();
    });
  }
}

void Scene::hold_bodies() {
  // Direct forcing inside the body (the viscous sub-steps otherwise carry fluid through it
  // between two projections where nu dt / h^2 is large; docs/validation.md): its interior
  // nodes are Dirichlet nodes of Eqs. 28-29 at U + omega x r, and Eq. 30 then meets the
  // constraint on the particle mesh as before. A free body (held coupling) is held where u^n
  // carries it, at X^n, in Eq. 28 only: the transport of Eq. 29 carries its rigid motion to
  // X^{n+1} (held there too, a body moving half a cell per step in shear drifted across the
  // streamlines: 0.0018 cm in 1 s at mid-gap of configs/neutral_disk_couette.json, against
  // 4e-5 so).
  held_.clear();
  std::vector<int> nodes;
  std::vector<double> vx, vy;
  std::vector<char> stokes_only;
  std::vector<char> taken(static_cast<std::size_t>(fluid_->mesh().n_nodes()), 0);
  const double t_next = time_ + options_.time.dt;
  for (int k = 0; k < particles_->n_bodies(); ++k) {
    if (!particles_->prescribed(k) && !free_hold_) continue;
    Eigen::Vector3d xi;  // prescribed: of t^{n+1}; free (held coupling): U^n, corrected later
    const bool free = !particles_->prescribed(k);
    if (free)
      xi << particles_->velocities().col(k), particles_->angular_velocities()[k];
    else
      xi = particles_->prescribed_velocity(k, t_next);
    auto hold = [&](int id, const Eigen::Vector2d& rel) {
      if (taken[static_cast<std::size_t>(id)]++) return;  // two held bodies overlap: the first
      held_.push_back({k, id, rel});
      nodes.push_back(id);
      vx.push_back(xi[0] - xi[2] * rel.y());
      vy.push_back(xi[1] + xi[2] * rel.x());
      stokes_only.push_back(free ? 1 : 0);
    };
    if (free)
      for_each_node_inside(k, free_hold_->x_n.col(k), free_hold_->theta_n[k], hold);
    else
      for_each_node_inside(k, hold);
  }
  fluid_->set_held_velocity(std::move(nodes), Eigen::Map<Eigen::VectorXd>(vx.data(), vx.size()),
                            Eigen::Map<Eigen::VectorXd>(vy.data(), vy.size()),
                            std::move(stokes_only));
}

void Scene::update_solid_fraction() {
  // The extra stress of a viscoelastic fluid is zero inside the rigid bodies (seed Section 2.2:
  // tau = 0 in P(t)); the indicator is built at X^{n+1}, where Eqs. 28-30 see the bodies.
  Eigen::VectorXd chi = Eigen::VectorXd::Zero(fluid_->mesh().n_nodes());
  for (int k = 0; k < particles_->n_bodies(); ++k)
    for_each_node_inside(k, [&](int id, const Eigen::Vector2d&) { chi[id] = 1.0; });
  fluid_->set_solid_fraction(chi);
}

void Scene::step() {
  const double dt = options_.time.dt;
  const double t_next = options_.time.start + static_cast<double>(step_ + 1) * dt;
  if (dry_) {
    ScopedTimer t(timers_["particles"]);
    dry_->step(dt);
  } else {
    if (particles_) {
      {
        ScopedTimer t(timers_["recover_particle_velocity"]);
        recover_particle_velocity();  // u^n -> U^n, omega^n
      }
      if (hold_momentum_) hold_mixture_momentum();
      std::vector<Eigen::Matrix2Xd> nodes_n;  // P(t^n), for the traction coupling
      if (traction_)
        for (int k = 0; k < particles_->n_bodies(); ++k) nodes_n.push_back(body_nodes(k));
      if (free_hold_) {  // X^n, where the held coupling holds the free bodies
        free_hold_->x_n = particles_->positions();
        free_hold_->theta_n = particles_->angles();
      }
      {
        ScopedTimer t(timers_["move_particles"]);
        move_particles();  // X^n -> X^{n+1}, A_c^{n+1}
      }
      if (traction_ && !free_hold_) {
        ScopedTimer t(timers_["spread_traction"]);
        spread_traction(nodes_n);  // forces on the excess mass -> nodal load of Eqs. 28-29
      }
    }
    if (particles_ && (particles_->any_prescribed() || free_hold_)) hold_bodies();
    {
      ScopedTimer t(timers_["stokes_step"]);
      stokes_step();  // u^n -> u^{n+1/3}, p^{n+1/3}
    }
    {
      ScopedTimer t(timers_["advection_step"]);
      advection_step();  // u^{n+1/3} -> u^{n+2/3}
    }
    if (particles_) {
      ScopedTimer t(timers_["rigidity_step"]);
      rigidity_step();  // u^{n+2/3} -> u^{n+1} on P(t^{n+1})
    }
  }
  ++step_;
  time_ = t_next;
  if (particles_ && fluid_) energy_guard_.check(mechanical_energy(), time_, step_);
}

void Scene::recover_particle_velocity() {
  // Eq. 24: M U^n = int_P rho_s u^n, I_p omega^n = int_P r x rho_s u^n, on the particle mesh
  // with Pi u^n (rigid_part: the L2(W) projection onto rigid motions, same moments).
  const auto& mesh = fluid_->mesh();
  const auto& ux = fluid_->velocity_x();
  const auto& uy = fluid_->velocity_y();
  for (int k = 0; k < particles_->n_bodies(); ++k) {
    const Eigen::Matrix2Xd nodes = body_nodes(k);
    const Eigen::Index n = nodes.cols();
    Eigen::VectorXd up(2 * n);
    for (Eigen::Index p = 0; p < n; ++p) {
      const auto loc = mesh.locate_clamped(nodes(0, p), nodes(1, p));
      double a = 0.0, b = 0.0;
      for (int q = 0; q < 3; ++q) {
        a += loc.weights[q] * ux[loc.nodes[q]];
        b += loc.weights[q] * uy[loc.nodes[q]];
      }
      up[p] = a;
      up[n + p] = b;
    }
    const auto w = particle_mass_matrix(nodes, particles_->mesh(k).triangles);
    const Eigen::Vector3d xi =
        particles_->prescribed(k)
            ? particles_->prescribed_velocity(k, time_)
            : rigid_part(up, w, rigid_modes(nodes, particles_->positions().col(k)));
    particles_->velocities().col(k) = xi.head<2>();
    particles_->angular_velocities()[k] = xi[2];
  }
  if (first_step_) {  // U^{-1} = U^0
    u_prev_ = particles_->velocities();
    omega_prev_ = particles_->angular_velocities();
    first_step_ = false;
  }
}

Eigen::Vector2d Scene::mixture_momentum() const {
  const double rho_f = options_.fluid->density;
  const auto& m = fluid_->lumped_mass();
  Eigen::Vector2d p(rho_f * m.dot(fluid_->velocity_x()), rho_f * m.dot(fluid_->velocity_y()));
  for (int k = 0; k < particles_->n_bodies(); ++k)
    p += (particles_->densities()[k] - rho_f) * particles_->mesh(k).area() *
         particles_->velocities().col(k);
  return p;
}

void Scene::hold_mixture_momentum() {
  // A uniform velocity d added to all of the fluid (no wall in a doubly periodic box) and to
  // every body (a translation is a rigid motion, so U^n and the history U^{n-1}, U^{n-2} of
  // the position update and the virtual mass shift with it): a Galilean change of frame.
  double mass = options_.fluid->density * fluid_->lumped_mass().sum();
  for (int k = 0; k < particles_->n_bodies(); ++k)
    mass += (particles_->densities()[k] - options_.fluid->density) * particles_->mesh(k).area();
  const Eigen::Vector2d d = (initial_momentum_ - mixture_momentum()) / mass;
  fluid_->velocity_x().array() += d.x();
  fluid_->velocity_y().array() += d.y();
  particles_->velocities().colwise() += d;
  u_prev_.colwise() += d;
  if (u_prev2_.cols() == u_prev_.cols()) u_prev2_.colwise() += d;
}

void Scene::move_particles() {
  // Eqs. 25-27 by the particle integrator; gravity is not applied here (it acts through the
  // fluid, Eqs. 28 and 30).
  const Eigen::Matrix2Xd u_n = particles_->velocities();
  const Eigen::VectorXd omega_n = particles_->angular_velocities();
  const particles::StepInput in{
      time_,   step_,   options_.time.dt, particles_->positions(), particles_->angles(), u_n,
      u_prev_, omega_n, omega_prev_};
  const particles::StepResult r = integrator_->step(*particles_, *collision_forces_, in);
  particles_->positions() = r.x;
  particles_->angles() = r.theta;
  collision_acc_ = r.collision_acceleration;
  collision_ang_acc_ = r.collision_angular_acceleration;
  u_prev2_ = u_prev_;
  omega_prev2_ = omega_prev_;
  u_prev_ = u_n;
  omega_prev_ = omega_n;
}

void Scene::stokes_step() {
  if (particles_ && fluid_->rheology().n_state_values() > 0) update_solid_fraction();
  if (particles_) {  // u^n is read again by Eq. 30
    ux_old_ = fluid_->velocity_x();
    uy_old_ = fluid_->velocity_y();
  }
  fluid_->stokes_step(time_ + options_.time.dt);
  if (free_hold_) balance_free_holds();
}

void Scene::balance_free_holds() {
  // The Stokes problem of Eq. 28 is linear in the held values: the step's solution for a free
  // body held at xi^n + d (xi^n = U^n + omega^n x r, hold_bodies) is the one just computed plus
  // sum_m d_m r_m, r_m its response to unit rigid mode m of one body's held nodes. The net force
  // and torque the held nodes of the free bodies exert on the fluid is then L^n + J d, J the
  // Jacobian of those loads over the modes; d solves L^n + J d = N, N the known forces on the
  // excess mass (excess_load: buoyant weight, collision), which Eq. 30 then leaves out as in
  // the traction coupling. At a steady creeping state the hold's load is the drag of the rigid
  // body: the direct-forcing version of the multiplier of Eqs. 28-30 solved together
  // (Glowinski et al. 1999, Sec. 4: the fluid inside P(t) moves rigidly), here on the nodes
  // strictly inside (a staircase, as for the prescribed bodies). The responses depend on the
  // held set only (the operator of Eq. 28 is fixed, Rheology.hpp): they are computed again,
  // each from the previous one, when a body has moved two cells (below).
  FreeHold& fh = *free_hold_;
  const int nb = particles_->n_bodies();
  std::vector<int> slot(static_cast<std::size_t>(nb), -1);
  int nf = 0;
  for (int k = 0; k < nb; ++k)
    if (!particles_->prescribed(k)) slot[static_cast<std::size_t>(k)] = nf++;
  const auto nm = static_cast<Eigen::Index>(3 * nf);
  // Net load per free body of nodal held forces f (in held_ order).
  auto loads = [&](auto&& fx, auto&& fy) {
    Eigen::VectorXd l = Eigen::VectorXd::Zero(nm);
    for (std::size_t m = 0; m < held_.size(); ++m) {
      const int i = slot[static_cast<std::size_t>(held_[m].body)];
      if (i < 0) continue;
      const double x = fx(m), y = fy(m);
      const Eigen::Vector2d& rel = held_[m].rel;
      l.segment<3>(3 * i) += Eigen::Vector3d(x, y, rel.x() * y - rel.y() * x);
    }
    return l;
  };
  std::vector<int> nodes(held_.size());
  for (std::size_t m = 0; m < held_.size(); ++m) nodes[m] = held_[m].node;
  // Responses of an earlier held set are kept until a body has moved two cells: on
  // configs/stokes_settling.json computing them again at every change of the set (each step),
  // after h / 2 or after 2 h moved the speed by 2e-5 of itself; the neutral disk in Couette
  // flow (tests/coupler, half a cell per step) turns at 0.9970, 0.9979, 1.0005 of the
  // reference rate after 1, 2, 4 cells (its step-to-step jitter is +-3 %), in 41, 28, 20 s.
  constexpr double refresh = 2.0;
  double moved = 0.0;  // since the responses, in cells
  if (fh.centres.cols() == nb)
    for (int k = 0; k < nb; ++k)
      if (slot[static_cast<std::size_t>(k)] >= 0)
        moved = std::max(
            moved, ((fh.x_n.col(k) - fh.centres.col(k)).norm() +
                    particles_->bounding_radii()[k] * std::abs(fh.theta_n[k] - fh.angles[k])) /
                       fluid_->mesh().h());
  const bool fresh = fh.centres.cols() == nb && (nodes == fh.nodes || moved < refresh);
  if (!fresh || fluid_->inertia_factor() != fh.inertia) {
    ScopedTimer t(timers_["held_responses"]);
    fh.responses.resize(static_cast<std::size_t>(nm));
    Eigen::MatrixXd jac(nm, nm);
    const auto nh = static_cast<Eigen::Index>(held_.size());
    for (Eigen::Index c = 0; c < nm; ++c) {
      const int i = static_cast<int>(c / 3), j = static_cast<int>(c % 3);
      Eigen::VectorXd hx = Eigen::VectorXd::Zero(nh), hy = Eigen::VectorXd::Zero(nh);
      for (Eigen::Index m = 0; m < nh; ++m) {
        const HeldNode& h = held_[static_cast<std::size_t>(m)];
        if (slot[static_cast<std::size_t>(h.body)] != i) continue;
        hx[m] = j == 0 ? 1.0 : j == 1 ? 0.0 : -h.rel.y();  // mode j: U_x, U_y, omega
        hy[m] = j == 0 ? 0.0 : j == 1 ? 1.0 : h.rel.x();
      }
      auto& r = fh.responses[static_cast<std::size_t>(c)];
      fh.response_iterations += fluid_->solve_held_response(hx, hy, r);
      ++fh.response_solves;
      jac.col(c) = loads([&](std::size_t m) { return r.fx[held_[m].node]; },
                         [&](std::size_t m) { return r.fy[held_[m].node]; });
    }
    fh.jacobian.compute(jac);
    fh.nodes = std::move(nodes);
    fh.inertia = fluid_->inertia_factor();
    fh.centres = fh.x_n;
    fh.angles = fh.theta_n;
  }
  const auto& hfx = fluid_->held_force_x();
  const auto& hfy = fluid_->held_force_y();
  Eigen::VectorXd target(nm);
  for (int k = 0; k < nb; ++k) {
    if (slot[static_cast<std::size_t>(k)] < 0) continue;
    const Eigen::Vector2d centre = fh.x_n.col(k);  // about X^n, as the held nodes' torque
    const Eigen::Matrix2Xd nodes_n =
        (rotation(fh.theta_n[k]) * particles_->mesh(k).nodes).colwise() + centre;
    target.segment<3>(3 * slot[static_cast<std::size_t>(k)]) =
        excess_load(k, nodes_n, centre, rigid_modes(nodes_n, centre));
  }
  const Eigen::VectorXd now = loads([&](std::size_t m) { return hfx[held_[m].node]; },
                                    [&](std::size_t m) { return hfy[held_[m].node]; });
  const Eigen::VectorXd d = fh.jacobian.solve(target - now);
  if (!d.allFinite())
    throw CouplingFailure("held coupling: the free bodies' hold has no finite solution at t = " +
                          fmt(time_ + options_.time.dt) + " (a body with no fluid node inside)");
  for (Eigen::Index c = 0; c < nm; ++c)
    fluid_->add_held_response(fh.responses[static_cast<std::size_t>(c)], d[c]);
}

void Scene::advection_step() {
  fluid_->advection_step(time_ + options_.time.dt);
}

Eigen::Vector3d Scene::excess_load(int k, const Eigen::Matrix2Xd& nodes,
                                   const Eigen::Vector2d& centre, const Eigen::MatrixXd& r) const {
  // Net force and torque of the known forces on the excess mass, on the particle mesh (so exact
  // for its own mass and inertia): N = R^T W [(rho_s - rho_f) g + rho_s (A_c + alpha_c x r)]
  // (Eqs. 27 and 30), times the body's traction share.
  const auto& tri = particles_->mesh(k).triangles;
  const Eigen::Index n = nodes.cols();
  const Eigen::SparseMatrix<double> w = particle_mass_matrix(nodes, tri);
  const double rho_s = particles_->densities()[k];
  const double drho = rho_s - options_.fluid->density;
  const Eigen::Vector2d g(options_.fluid->gravity[0], options_.fluid->gravity[1]);
  const Eigen::Vector2d ac = collision_acc_.col(k);
  const double alpha = collision_ang_acc_[k];
  Eigen::VectorXd fx(n), fy(n);
  for (Eigen::Index p = 0; p < n; ++p) {
    const double rx = nodes(0, p) - centre.x(), ry = nodes(1, p) - centre.y();
    fx[p] = drho * g.x() + rho_s * (ac.x() - alpha * ry);
    fy[p] = drho * g.y() + rho_s * (ac.y() + alpha * rx);
  }
  const Eigen::Vector3d net =
      r.topRows(n).transpose() * (w * fx) + r.bottomRows(n).transpose() * (w * fy);
  return traction_share_[k] * net;
}

Eigen::VectorXd Scene::excess_traction(int k, const Eigen::Matrix2Xd& nodes) const {
  // excess_load spread as the uniform traction S R (R^T S R)^-1 N.
  const Eigen::Index n = nodes.cols();
  const Eigen::Vector2d centre = particles_->positions().col(k);
  const Eigen::MatrixXd r = rigid_modes(nodes, centre);
  const Eigen::SparseMatrix<double>& s = boundary_mass_[k];
  Eigen::MatrixXd sr(2 * n, 3);
  sr.topRows(n) = s * r.topRows(n);
  sr.bottomRows(n) = s * r.bottomRows(n);
  return sr * (r.transpose() * sr).ldlt().solve(excess_load(k, nodes, centre, r));
}

void Scene::spread_traction(const std::vector<Eigen::Matrix2Xd>& nodes_n) {
  // At X^n, where u^n carries the bodies until the advection sub-step moves them: a body may
  // cross cells in one step of an inertial flow. Pi^T spreads (Projection.hpp).
  const auto& mesh = fluid_->mesh();
  Eigen::VectorXd fx = Eigen::VectorXd::Zero(mesh.n_nodes());
  Eigen::VectorXd fy = Eigen::VectorXd::Zero(mesh.n_nodes());
  for (int k = 0; k < particles_->n_bodies(); ++k) {
    const Eigen::Matrix2Xd& nodes = nodes_n[k];
    const Eigen::Index n = nodes.cols();
    const Eigen::VectorXd f = excess_traction(k, nodes);
    for (Eigen::Index p = 0; p < n; ++p) {
      const auto loc = mesh.locate_clamped(nodes(0, p), nodes(1, p));
      for (int q = 0; q < 3; ++q) {
        fx[loc.nodes[q]] += loc.weights[q] * f[p];
        fy[loc.nodes[q]] += loc.weights[q] * f[n + p];
      }
    }
  }
  fluid_->set_nodal_load(std::move(fx), std::move(fy));
}

void Scene::rigidity_step() {
  const auto& mesh = fluid_->mesh();
  const auto& ux = fluid_->velocity_x();
  const auto& uy = fluid_->velocity_y();
  const int nb = particles_->n_bodies();
  const bool rigid_inertia = options_.rigidity.excess_inertia == "rigid";  // SceneOptions.hpp
  std::vector<RigidBodyInput> bodies(nb);
  for (int k = 0; k < nb; ++k) {
    auto& b = bodies[k];
    b.nodes = body_nodes(k);
    b.triangles = &particles_->mesh(k).triangles;
    b.centre = particles_->positions().col(k);
    b.density = particles_->densities()[k];
    b.collision_acc = collision_acc_.col(k);
    b.collision_ang_acc = collision_ang_acc_[k];
    const Eigen::Index n = b.nodes.cols();
    b.locations.resize(n);
    b.convective.resize(rigid_inertia ? 0 : 2 * n);
    for (Eigen::Index p = 0; p < n; ++p) {
      if (!mesh.contains(b.nodes(0, p), b.nodes(1, p)))
        throw CouplingFailure("body " + std::to_string(k) + " left the fluid domain at t = " +
                              fmt(time_ + options_.time.dt) + " (a particle-mesh node at (" +
                              fmt(b.nodes(0, p)) + ", " + fmt(b.nodes(1, p)) + "))");
      const auto loc = mesh.locate(b.nodes(0, p), b.nodes(1, p));
      b.locations[p] = {loc.nodes, loc.weights};
      if (rigid_inertia) continue;  // the body's own centripetal term (RigidityAssembly.cpp)
      // c = (u^{n+2/3} . grad) u^{n+2/3}: P1 gradient of the holding fluid triangle (Eq. 30)
      Eigen::Vector2d xyz[3];
      double u = 0.0, v = 0.0;
      const auto corners = mesh.vertex_coordinates(loc.nodes);  // where they are (periodic)
      for (int q = 0; q < 3; ++q) {
        xyz[q] = {corners[q][0], corners[q][1]};
        u += loc.weights[q] * ux[loc.nodes[q]];
        v += loc.weights[q] * uy[loc.nodes[q]];
      }
      const auto tri = p1_triangle(xyz[0], xyz[1], xyz[2]);
      Eigen::Vector2d gu = Eigen::Vector2d::Zero(), gv = Eigen::Vector2d::Zero();
      for (int q = 0; q < 3; ++q) {
        gu += tri.grad.row(q).transpose() * ux[loc.nodes[q]];
        gv += tri.grad.row(q).transpose() * uy[loc.nodes[q]];
      }
      b.convective[p] = u * gu.x() + v * gu.y();
      b.convective[n + p] = u * gv.x() + v * gv.y();
    }
    if (rigid_inertia) {
      b.rigid_inertia = true;
      b.motion_n << u_prev_.col(k), omega_prev_[k];  // U^n (Eq. 24 at the step's start)
    }
    if (traction_) b.applied_force = excess_traction(k, b.nodes);  // at X^{n+1}
    if (b.density < options_.fluid->density && options_.rigidity.virtual_mass > 0.0) {
      // Virtual mass (Scene.hpp): at the call u_prev_ holds U^n, u_prev2_ U^{n-1}.
      b.virtual_density = options_.rigidity.virtual_mass * options_.fluid->density;
      b.previous_change << u_prev_.col(k) - u_prev2_.col(k), omega_prev_[k] - omega_prev2_[k];
    }
  }
  // Clusters touch disjoint fluid nodes, so each reads u^{n+2/3} where no other one writes.
  const RigidFluidInput in{&fluid_->lumped_mass(),
                           &fluid_->dirichlet_mask(),
                           &ux,
                           &uy,
                           &ux_old_,
                           &uy_old_,
                           options_.fluid->density,
                           options_.time.dt,
                           Eigen::Vector2d(options_.fluid->gravity[0], options_.fluid->gravity[1]),
                           fluid_->inertia_factor()};
  last_rigidity_residual_ = 0.0;
  last_rigidity_iterations_ = 0;
  std::vector<int> free_ids, prescribed_ids;
  for (int k = 0; k < nb; ++k) (particles_->prescribed(k) ? prescribed_ids : free_ids).push_back(k);
  // Bodies of prescribed motion first (PrescribedMotion.hpp); the fluid nodes they set are then
  // fixed for the free bodies, so a free body touching one meets both constraints.
  std::vector<char> fixed_with_prescribed;
  RigidFluidInput in_free = in;
  if (!prescribed_ids.empty()) {
    fixed_with_prescribed = fluid_->dirichlet_mask();
    in_free.fixed = &fixed_with_prescribed;
    for (const auto& cluster : rigidity_clusters(bodies, prescribed_ids)) {
      Projection pi;
      const RigidityProblem problem = assemble_rigidity_problem(bodies, cluster, in, pi);
      std::vector<Eigen::Vector3d> xi;
      std::vector<Eigen::Vector2d> centres;
      for (int k : cluster) {
        xi.push_back(particles_->prescribed_velocity(k, time_ + options_.time.dt));
        centres.push_back(bodies[k].centre);
      }
      Eigen::Matrix2Xd xy(2, pi.n_local());
      for (Eigen::Index i = 0; i < pi.n_local(); ++i) {
        const auto c = mesh.node_coordinates(pi.global()[i]);
        xy.col(i) << c[0], c[1];
      }
      const PrescribedResult res =
          solve_prescribed(problem, xi, xy, centres, [&mesh](const Eigen::Vector2d& d) {
            const auto m = mesh.minimum_image(d.x(), d.y());
            return Eigen::Vector2d(m[0], m[1]);
          });
      if (!res.u.allFinite())
        throw CouplingFailure(
            "rigidity step of a prescribed body gave a non-finite velocity at t = " +
            fmt(time_ + options_.time.dt));
      RigidityResult as_rigidity;
      as_rigidity.u = res.u;
      scatter_rigidity_result(pi, as_rigidity, fluid_->velocity_x(), fluid_->velocity_y());
      for (int g : pi.global()) fixed_with_prescribed[g] = 1;
      for (std::size_t j = 0; j < cluster.size(); ++j) hydro_load_.col(cluster[j]) = res.load[j];
      last_rigidity_residual_ = std::max(last_rigidity_residual_, res.residual);
    }
    // and what holding their interior nodes took from the fluid in Eqs. 28-29
    const auto& hx = fluid_->held_force_x();
    const auto& hy = fluid_->held_force_y();
    for (const HeldNode& h : held_) {
      if (!particles_->prescribed(h.body)) continue;  // a free body's load is its balance
      const double fx = hx[h.node], fy = hy[h.node];
      hydro_load_.col(h.body) -= Eigen::Vector3d(fx, fy, h.rel.x() * fy - h.rel.y() * fx);
    }
  }
  const double dt = options_.time.dt;
  const Eigen::Vector2d g(options_.fluid->gravity[0], options_.fluid->gravity[1]);
  for (const auto& cluster : rigidity_clusters(bodies, free_ids)) {
    Projection pi;
    const RigidityProblem problem = assemble_rigidity_problem(bodies, cluster, in_free, pi);
    const RigidityResult res = rigidity_->solve(problem);
    if (!res.u.allFinite())
      throw CouplingFailure("rigidity step gave a non-finite velocity at t = " +
                            fmt(time_ + options_.time.dt));
    scatter_rigidity_result(pi, res, fluid_->velocity_x(), fluid_->velocity_y());
    for (std::size_t j = 0; j < cluster.size(); ++j) {
      const int k = cluster[j];
      // The body's momentum balance over the step (hydrodynamic_loads(); u_prev_ holds U^n).
      const double m = particles_->masses()[k], inertia = particles_->inertias()[k];
      const Eigen::Vector2d du = res.rigid[j].head<2>() - u_prev_.col(k);
      hydro_load_.col(k).head<2>() = m * (du / dt - g - collision_acc_.col(k));
      hydro_load_(2, k) =
          inertia * ((res.rigid[j][2] - omega_prev_[k]) / dt - collision_ang_acc_[k]);
      particles_->velocities().col(k) = res.rigid[j].head<2>();
      particles_->angular_velocities()[k] = res.rigid[j][2];
    }
    last_rigidity_residual_ = std::max(last_rigidity_residual_, res.residual);
    rigidity_iterations_ += res.iterations;
    last_rigidity_iterations_ += res.iterations;
  }
  max_rigidity_residual_ = std::max(max_rigidity_residual_, last_rigidity_residual_);
}

}  // namespace dlm::coupler
