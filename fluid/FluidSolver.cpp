#include "fluid/FluidSolver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "fluid/FluidFailure.hpp"
#include "fluid/VectorKernels.hpp"

namespace dlm::fluid {

namespace {

const FluidOptions& validated(const FluidOptions& o, double dt) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("fluid options: " + what);
  };
  require(dt > 0.0 && std::isfinite(dt), "dt must be > 0 s (got " + std::to_string(dt) + ")");
  require(o.density > 0.0, "density must be > 0 g/cm^3 (got " + std::to_string(o.density) + ")");
  require(o.alpha > 0.0 && o.alpha <= 1.0, "alpha must be in (0, 1]");
  require(o.beta >= 0.0 && o.beta <= 1.0, "beta must be in [0, 1]");
  require(o.alpha + o.beta <= 1.0 + 1e-12, "alpha + beta must be <= 1 (gamma = 1 - alpha - beta)");
  require(o.time_scheme == "splitting" || o.time_scheme == "bdf2",
          "time_scheme must be \"splitting\" or \"bdf2\" (got \"" + o.time_scheme + "\")");
  require(
      o.time_scheme != "bdf2" || (o.alpha == 1.0 && o.beta == 0.0),
      "time_scheme \"bdf2\" solves the whole viscosity in one step: alpha must be 1 and beta 0");
  require(o.solver_tol > 0.0 && o.solver_tol < 1.0, "solver_tol must be in (0, 1)");
  require(o.max_iterations >= 1, "max_iterations must be >= 1");
  require(o.max_speed > 0.0, "max_speed must be > 0 cm/s");
  require(o.n_threads >= 0, "n_threads must be >= 0 (0 = all cores)");
  require(std::isfinite(o.gravity[0]) && std::isfinite(o.gravity[1]), "gravity must be finite");
  require(std::isfinite(o.body_force[0]) && std::isfinite(o.body_force[1]),
          "body_force must be finite");
  require(o.h > 0.0, "h must be > 0 cm");
  // The 2h pressure mesh needs an even number of cells per side (and 3 across a periodic one).
  StructuredMesh(o.lx, o.ly, 2.0 * o.h, o.periodic);
  return o;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

FluidSolver::FluidSolver(const FluidOptions& options, double dt)
    : options_(validated(options, dt)),
      dt_(dt),
      mesh_(options.lx, options.ly, options.h, options.periodic),
      pressure_mesh_(options.lx, options.ly, 2.0 * options.h, options.periodic),
      walls_(options.walls) {
#ifdef _OPENMP
  if (options.n_threads > 0) omp_set_num_threads(options.n_threads);
#endif
  if (options.n_threads > 0) Eigen::setNbThreads(options.n_threads);
  rheology_ = make_rheology(options_);
  advection_ = make_advection_scheme(options_.advection, mesh_, pressure_mesh_);
  ops_ = std::make_unique<FluidOperators>(mesh_, pressure_mesh_);
  dirichlet_.assign(static_cast<std::size_t>(mesh_.n_nodes()), 0);
  for (int n = 0; n < mesh_.n_nodes(); ++n) dirichlet_[n] = walls_.is_dirichlet(mesh_, n) ? 1 : 0;
  walls_.fill(mesh_, wall_x_, wall_y_);
  check_wall_flux();
  // Pressure nodes on an outflow side (the velocity node at the same point is a free boundary
  // node): p = 0 there in the Stokes preconditioner (StokesSolver.hpp).
  std::vector<char>& pressure_outflow = pressure_outflow_;
  if (walls_.has_outflow()) {
    pressure_outflow.assign(static_cast<std::size_t>(pressure_mesh_.n_nodes()), 0);
    for (int q = 0; q < pressure_mesh_.n_nodes(); ++q) {
      const auto xy = pressure_mesh_.node_coordinates(q);
      const int v = mesh_.node_id(static_cast<int>(std::lround(xy[0] / mesh_.h())),
                                  static_cast<int>(std::lround(xy[1] / mesh_.h())));
      pressure_outflow[static_cast<std::size_t>(q)] = mesh_.on_boundary(v) && !dirichlet_[v];
    }
    for (int n = 0; n < mesh_.n_nodes(); ++n)
      if (mesh_.on_boundary(n) && !dirichlet_[n]) outflow_all_.push_back(n);
  }
  const double eta = rheology_->implicit_viscosity();
  bdf2_ = options_.time_scheme == "bdf2";
  const double c_mass = options_.density / dt_;
  // bdf2 starts with rho/dt too (its backward Euler first step; stokes_step switches).
  held_mask_.assign(dirichlet_.size(), 0);
  kept_in_transport_.assign(dirichlet_.size(), 0);
  stokes_ = std::make_unique<StokesSolver>(*ops_, dirichlet_, c_mass, options_.alpha * eta,
                                           options_.solver_tol, options_.max_iterations,
                                           options_.velocity_solver, pressure_outflow);
  if (options_.beta > 0.0 && options_.beta != options_.alpha) {
    beta_block_ = make_velocity_block_solver(options_.velocity_solver, *ops_, dirichlet_, c_mass,
                                             options_.beta * eta, options_.solver_tol);
  }
  ux_ = wall_x_;
  uy_ = wall_y_;
  p_ = Eigen::VectorXd::Zero(pressure_mesh_.n_nodes());
}

FluidSolver::~FluidSolver() = default;

void FluidSolver::check_wall_flux() const {
  // Compatibility of the wall data with B u = 0: zero net flux, int div u_Gamma = 0 (an outflow
  // side takes whatever flux the others give).
  if (walls_.has_outflow()) return;
  const Eigen::VectorXd div = ops_->divergence_x() * wall_x_ + ops_->divergence_y() * wall_y_;
  const double wall_speed = std::max(wall_x_.cwiseAbs().maxCoeff(), wall_y_.cwiseAbs().maxCoeff());
  const double scale = 2.0 * (options_.lx + options_.ly) * wall_speed;  // cm^2/s
  if (std::abs(div.sum()) > 1e-10 * scale) {
    char flux[32];
    std::snprintf(flux, sizeof flux, "%.6g", -div.sum());
    throw std::invalid_argument(
        std::string("fluid.walls: the wall velocities have a net flux of ") + flux +
        " cm^2/s into the domain; incompressible flow needs zero");
  }
}

void FluidSolver::update_wall_data(double t) {
  // Both sub-steps of a step ask for t_{n+1}: evaluate (and check the flux) once.
  if (t == wall_time_) return;
  if (!wall_data_) {
    if (!walls_.time_dependent()) return;
    walls_.fill(mesh_, wall_x_, wall_y_, t);  // 0 at interior and outflow nodes
    check_wall_flux();
    wall_time_ = t;  // after the check: a refused flux is refused again
    return;
  }
  for (int n = 0; n < mesh_.n_nodes(); ++n) {
    if (!dirichlet_[n]) continue;
    const auto xy = mesh_.node_coordinates(n);
    const auto u = wall_data_(xy[0], xy[1], t);
    wall_x_[n] = u[0];
    wall_y_[n] = u[1];
  }
  check_wall_flux();
  wall_time_ = t;
}

void FluidSolver::impose_walls() {
  for (int n = 0; n < mesh_.n_nodes(); ++n) {
    if (!dirichlet_[n]) continue;
    ux_[n] = wall_x_[n];
    uy_[n] = wall_y_[n];
  }
}

void FluidSolver::impose_held() {
  for (std::size_t k = 0; k < held_.size(); ++k) {
    if (!stokes_only_.empty() && stokes_only_[k]) continue;
    ux_[held_[k]] = held_x_[static_cast<Eigen::Index>(k)];
    uy_[held_[k]] = held_y_[static_cast<Eigen::Index>(k)];
  }
}

void FluidSolver::set_held_velocity(std::vector<int> nodes, Eigen::VectorXd ux, Eigen::VectorXd uy,
                                    std::vector<char> stokes_only) {
  const auto n = static_cast<std::size_t>(mesh_.n_nodes());
  if (ux.size() != static_cast<Eigen::Index>(nodes.size()) || uy.size() != ux.size() ||
      (!stokes_only.empty() && stokes_only.size() != nodes.size()))
    throw std::invalid_argument("FluidSolver::set_held_velocity: " + std::to_string(nodes.size()) +
                                " nodes with " + std::to_string(ux.size()) + " and " +
                                std::to_string(uy.size()) + " values, " +
                                std::to_string(stokes_only.size()) + " flags");
  std::vector<char> mask(n, 0);
  for (int node : nodes) {
    if (node < 0 || static_cast<std::size_t>(node) >= n ||
        dirichlet_[static_cast<std::size_t>(node)] || mask[static_cast<std::size_t>(node)])
      throw std::invalid_argument("FluidSolver::set_held_velocity: node " + std::to_string(node) +
                                  " is out of range, a wall node or given twice");
    mask[static_cast<std::size_t>(node)] = 1;
  }
  if (mask != held_mask_) {
    held_mask_.swap(mask);
    held_changed_ = true;
  }
  kept_in_transport_ = held_mask_;
  for (std::size_t k = 0; k < stokes_only.size(); ++k)
    if (stokes_only[k]) kept_in_transport_[static_cast<std::size_t>(nodes[k])] = 0;
  held_ = std::move(nodes);
  stokes_only_ = std::move(stokes_only);
  held_x_ = std::move(ux);
  held_y_ = std::move(uy);
}

void FluidSolver::hold_in_velocity_blocks() {
  bool built = stokes_->set_held(held_mask_);
  if (beta_block_) built = beta_block_->set_held(held_mask_) || built;
  if (built) ++stats_.velocity_block_builds;
  held_changed_ = false;
}

RheologyContext FluidSolver::context(double t) const {
  return RheologyContext{mesh_, pressure_mesh_, *ops_, ux_, uy_, dt_, t};
}

void FluidSolver::check_fields(const char* where, double t) const {
  for (int c = 0; c < 2; ++c) {
    const Eigen::VectorXd& u = c == 0 ? ux_ : uy_;
    const auto bad = kernels::first_non_finite(u);
    if (bad >= 0) {
      const int n = static_cast<int>(bad);
      throw FluidFailure(std::string(where) + " at t = " + std::to_string(t) +
                         " s: non-finite velocity at node (" + std::to_string(mesh_.node_i(n)) +
                         ", " + std::to_string(mesh_.node_j(n)) + ")");
    }
    Eigen::Index n = 0;
    const double m = u.cwiseAbs().maxCoeff(&n);
    if (m > options_.max_speed) {
      throw FluidFailure(std::string(where) + " at t = " + std::to_string(t) +
                         " s: diverging, |u| = " + std::to_string(m) +
                         " cm/s > max_speed at node (" +
                         std::to_string(mesh_.node_i(static_cast<int>(n))) + ", " +
                         std::to_string(mesh_.node_j(static_cast<int>(n))) + ")");
    }
  }
  if (kernels::first_non_finite(p_) >= 0) {
    throw FluidFailure(std::string(where) + " at t = " + std::to_string(t) +
                       " s: non-finite pressure");
  }
}

void FluidSolver::stokes_step(double t_next) {
  const auto t0 = std::chrono::steady_clock::now();
  update_wall_data(t_next);
  if (held_changed_) hold_in_velocity_blocks();
  if (!held_.empty()) {
    bc_x_ = wall_x_;
    bc_y_ = wall_y_;
    for (std::size_t k = 0; k < held_.size(); ++k) {
      bc_x_[held_[k]] = held_x_[static_cast<Eigen::Index>(k)];
      bc_y_[held_[k]] = held_y_[static_cast<Eigen::Index>(k)];
    }
  }
  const double rho = options_.density;
  // Eq. 28 right-hand side: (rho/dt) M u^n + rho M g (+ rho M f) (+ explicit extra stress);
  // bdf2: (rho/dt) M u~ with u~ = (4 u^n o X1 - u^{n-1} o X2) / 2 (FluidSolver.hpp).
  Eigen::VectorXd hx;
  Eigen::VectorXd hy;
  if (bdf2_) {
    const auto ta = std::chrono::steady_clock::now();
    // The first step is backward Euler (rho/dt), the others BDF2 (3 rho / (2 dt)).
    inertia_ = prev_x_.size() == 0 ? 1.0 : 1.5;
    stokes_->set_mass_coefficient(inertia_ * rho / dt_);
    bdf2_history(hx, hy);
    transport_seconds_ = seconds_since(ta);
  }
  Eigen::VectorXd fx = (rho / dt_) * (ops_->mass() * (bdf2_ ? hx : ux_));
  Eigen::VectorXd fy = (rho / dt_) * (ops_->mass() * (bdf2_ ? hy : uy_));
  // int (g + f) phi_i = (g + f) m_i (exact for constants)
  fx += (rho * (options_.gravity[0] + options_.body_force[0])) * ops_->lumped_mass();
  fy += (rho * (options_.gravity[1] + options_.body_force[1])) * ops_->lumped_mass();
  if (body_force_) {
    Eigen::VectorXd bx(mesh_.n_nodes());
    Eigen::VectorXd by(mesh_.n_nodes());
    for (int n = 0; n < mesh_.n_nodes(); ++n) {
      const auto xy = mesh_.node_coordinates(n);
      const auto f = body_force_(xy[0], xy[1], t_next);
      bx[n] = f[0];
      by[n] = f[1];
    }
    fx += rho * (ops_->mass() * bx);
    fy += rho * (ops_->mass() * by);
  }
  rheology_->add_stokes_rhs(context(t_next), fx, fy);
  if (load_x_.size()) {
    const double share = options_.alpha / (options_.alpha + options_.beta);
    fx += share * load_x_;
    fy += share * load_y_;
  }
  // u^n -> u^{n+1/3}, p^n (warm start) -> p^{n+1/3}.
  const auto r = stokes_->solve(fx, fy, boundary_x(), boundary_y(), ux_, uy_, p_);
  if (held_.empty()) {
    held_fx_.resize(0);
    held_fy_.resize(0);
  } else {  // what holding took: the residual A u - B^T p - f of the held rows
    const auto& a = stokes_->velocity_block().full_matrix();  // row-major: the held rows only
    const Eigen::VectorXd gx = ops_->divergence_x().transpose() * p_;
    const Eigen::VectorXd gy = ops_->divergence_y().transpose() * p_;
    held_fx_.setZero(mesh_.n_nodes());
    held_fy_.setZero(mesh_.n_nodes());
    for (int node : held_) {
      held_fx_[node] = a.row(node).dot(ux_) - gx[node] - fx[node];
      held_fy_[node] = a.row(node).dot(uy_) - gy[node] - fy[node];
    }
  }
  stats_.stokes_iterations = r.iterations;
  stats_.stokes_residual = r.residual;
  check_fields(bdf2_ ? "stokes_step (bdf2)" : "stokes_step (Eq. 28)", t_next);
  stats_.stokes_seconds = seconds_since(t0) - transport_seconds_;
}

int FluidSolver::solve_held_response(const Eigen::VectorXd& hx, const Eigen::VectorXd& hy,
                                     HeldResponse& r) {
  const auto nh = static_cast<Eigen::Index>(held_.size());
  if (hx.size() != nh || hy.size() != nh)
    throw std::invalid_argument("FluidSolver::solve_held_response: " + std::to_string(nh) +
                                " held nodes with " + std::to_string(hx.size()) + " and " +
                                std::to_string(hy.size()) + " values");
  if (held_changed_) hold_in_velocity_blocks();
  const Eigen::Index n = mesh_.n_nodes();
  Eigen::VectorXd bx = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd by = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < nh; ++k) {
    bx[held_[static_cast<std::size_t>(k)]] = hx[k];
    by[held_[static_cast<std::size_t>(k)]] = hy[k];
  }
  if (r.ux.size() != n || r.uy.size() != n) {
    r.ux.setZero(n);
    r.uy.setZero(n);
  }
  if (r.p.size() != pressure_mesh_.n_nodes()) r.p.setZero(pressure_mesh_.n_nodes());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const auto result = stokes_->solve(zero, zero, bx, by, r.ux, r.uy, r.p);
  // The held rows' residual A u - B^T p (no load), as in stokes_step.
  const auto& a = stokes_->velocity_block().full_matrix();
  const Eigen::VectorXd gx = ops_->divergence_x().transpose() * r.p;
  const Eigen::VectorXd gy = ops_->divergence_y().transpose() * r.p;
  r.fx.setZero(n);
  r.fy.setZero(n);
  for (const int node : held_) {
    r.fx[node] = a.row(node).dot(r.ux) - gx[node];
    r.fy[node] = a.row(node).dot(r.uy) - gy[node];
  }
  return result.iterations;
}

void FluidSolver::add_held_response(const HeldResponse& r, double c) {
  const auto nh = static_cast<Eigen::Index>(held_.size());
  if (r.ux.size() != ux_.size() || r.p.size() != p_.size() || r.fx.size() != ux_.size() ||
      held_fx_.size() != ux_.size())
    throw std::invalid_argument(
        "FluidSolver::add_held_response: not a response of this mesh, or no held step");
  ux_ += c * r.ux;
  uy_ += c * r.uy;
  p_ += c * r.p;
  for (Eigen::Index k = 0; k < nh; ++k) {
    const int node = held_[static_cast<std::size_t>(k)];
    held_x_[k] += c * r.ux[node];
    held_y_[k] += c * r.uy[node];
    bc_x_[node] = held_x_[k];  // the data of Eq. 29's viscous solve (boundary_x())
    bc_y_[node] = held_y_[k];
    held_fx_[node] += c * r.fx[node];
    held_fy_[node] += c * r.fy[node];
  }
}

void FluidSolver::bdf2_history(Eigen::VectorXd& hx, Eigen::VectorXd& hy) {
  if (prev_x_.size() == 0) {  // first step: backward Euler along the characteristics of u^0
    advection_->transport(ux_, uy_, dt_, hx, hy);
  } else {
    // Boukir et al. (1997): u^n at the feet X1 (over dt, in the extrapolated u^{n+1/2}) and
    // u^{n-1} at the feet X2 (over 2 dt, in u^n); the history (4 a - b) / 2.
    const Eigen::VectorXd wx = 1.5 * ux_ - 0.5 * prev_x_;
    const Eigen::VectorXd wy = 1.5 * uy_ - 0.5 * prev_y_;
    advection_->transport_by(wx, wy, dt_, ux_, uy_, hx, hy);
    Eigen::VectorXd bx;
    Eigen::VectorXd by;
    advection_->transport_by(ux_, uy_, 2.0 * dt_, prev_x_, prev_y_, bx, by);
    hx = 2.0 * hx - 0.5 * bx;
    hy = 2.0 * hy - 0.5 * by;
  }
  prev_x_ = ux_;
  prev_y_ = uy_;
}

void FluidSolver::advect_velocity() {
  // u~ = u^{n+1/3} at the feet of the characteristics.
  Eigen::VectorXd tx;
  Eigen::VectorXd ty;
  advection_->transport(ux_, uy_, dt_, tx, ty);
  keep_periodic_momentum(ux_, uy_, tx, ty);
  if (options_.beta > 0.0) {
    // Eq. 29, implicit viscous part: ((rho/dt) M + beta eta K) u^{n+2/3} = (rho/dt) M u~.
    const double c = options_.density / dt_;
    Eigen::VectorXd fx = c * (ops_->mass() * tx);
    Eigen::VectorXd fy = c * (ops_->mass() * ty);
    if (load_x_.size()) {
      const double share = options_.beta / (options_.alpha + options_.beta);
      fx += share * load_x_;
      fy += share * load_y_;
    }
    const VelocityBlockSolver& block = beta_block_ ? *beta_block_ : stokes_->velocity_block();
    ux_.swap(tx);  // u~: the initial guess of a multigrid solve (mass-dominated: close)
    uy_.swap(ty);
    block.solve_full(fx, fy, boundary_x(), boundary_y(), ux_, uy_);
    if (!held_.empty()) {
      const auto& a = block.full_matrix();
      for (int node : held_) {
        held_fx_[node] += a.row(node).dot(ux_) - fx[node];
        held_fy_[node] += a.row(node).dot(uy_) - fy[node];
      }
    }
  } else {
    ux_ = tx;
    uy_ = ty;
    impose_walls();
    // Setting a held node again gives the fluid the momentum rho m_i (u_held - u~) in dt.
    const double c = options_.density / dt_;
    const Eigen::VectorXd& m = ops_->lumped_mass();
    for (std::size_t k = 0; k < held_.size(); ++k) {
      if (!stokes_only_.empty() && stokes_only_[k]) continue;  // released: transported freely
      const int node = held_[k];
      held_fx_[node] += c * m[node] * (held_x_[static_cast<Eigen::Index>(k)] - ux_[node]);
      held_fy_[node] += c * m[node] * (held_y_[static_cast<Eigen::Index>(k)] - uy_[node]);
    }
    impose_held();
  }
}

void FluidSolver::keep_periodic_momentum(const Eigen::VectorXd& bx, const Eigen::VectorXd& by,
                                         Eigen::VectorXd& tx, Eigen::VectorXd& ty) const {
  // Along a periodic direction transport conserves the momentum component: no flux through
  // the seam and none through a wall (u . n = 0; not done with an open side or inflow). The
  // semi-Lagrangian interpolation does not; its deficit over the nodes it sets (not walls, not
  // held) is added back uniformly there, a global conservation fixer (Priestley 1993, Mon. Wea.
  // Rev. 121; the local error is left).
  const auto [px, py] = ops_->periodicity();
  if ((!px && !py) || walls_.has_outflow()) return;  // an open side lets momentum through
  for (int n = 0; n < mesh_.n_nodes(); ++n) {        // and so does a wall with a normal velocity
    if (!dirichlet_[static_cast<std::size_t>(n)]) continue;
    const auto f = mesh_.boundary_flags(n);
    const bool normal_x = f & (StructuredMesh::left_flag | StructuredMesh::right_flag);
    const bool normal_y = f & (StructuredMesh::bottom_flag | StructuredMesh::top_flag);
    if ((normal_x && wall_x_[n] != 0.0) || (normal_y && wall_y_[n] != 0.0)) return;
  }
  const Eigen::VectorXd& m = ops_->lumped_mass();
  double mass = 0.0, dx = 0.0, dy = 0.0;
  for (int n = 0; n < mesh_.n_nodes(); ++n) {
    if (dirichlet_[static_cast<std::size_t>(n)] || kept_in_transport_[static_cast<std::size_t>(n)])
      continue;
    mass += m[n];
    dx += m[n] * (bx[n] - tx[n]);
    dy += m[n] * (by[n] - ty[n]);
  }
  if (!(mass > 0.0)) return;
  for (int n = 0; n < mesh_.n_nodes(); ++n) {
    if (dirichlet_[static_cast<std::size_t>(n)] || kept_in_transport_[static_cast<std::size_t>(n)])
      continue;
    if (px) tx[n] += dx / mass;
    if (py) ty[n] += dy / mass;
  }
}

void FluidSolver::advection_step(double t_next) {
  const auto t0 = std::chrono::steady_clock::now();
  update_wall_data(t_next);
  if (!bdf2_) advect_velocity();  // bdf2: u^{n+1} is complete after stokes_step
  rheology_->advance(context(t_next));
  check_fields("advection_step (Eq. 29)", t_next);
  if (!outflow_all_.empty()) {  // backflow: inward normal speed at the outflow nodes
    double back = 0.0;
    for (int n : outflow_all_) {
      const auto f = mesh_.boundary_flags(n);
      const double un = f & StructuredMesh::right_flag  ? ux_[n]
                        : f & StructuredMesh::left_flag ? -ux_[n]
                        : f & StructuredMesh::top_flag  ? uy_[n]
                                                        : -uy_[n];  // outward normal speed
      back = std::max(back, -un);
    }
    // Round-off is not backflow: below 1e-6 of the largest nodal speed it counts as none.
    const double u_max = std::max(ux_.cwiseAbs().maxCoeff(), uy_.cwiseAbs().maxCoeff());
    if (back <= 1e-6 * u_max) back = 0.0;
    stats_.outflow_backflow = back;
    if (back > stats_.max_outflow_backflow) {
      stats_.max_outflow_backflow = back;
      stats_.max_outflow_backflow_time = t_next;
    }
  }
  stats_.advection_seconds = seconds_since(t0) + transport_seconds_;
}

void FluidSolver::set_nodal_load(Eigen::VectorXd fx, Eigen::VectorXd fy) {
  const Eigen::Index n = mesh_.n_nodes();
  if (fx.size() != fy.size() || (fx.size() != 0 && fx.size() != n))
    throw std::invalid_argument("FluidSolver::set_nodal_load: " + std::to_string(fx.size()) +
                                " and " + std::to_string(fy.size()) + " values for " +
                                std::to_string(n) + " velocity nodes");
  if (fx.size() == 0) {
    load_x_.resize(0);
    load_y_.resize(0);
    return;
  }
  // F_i is a lumped nodal force: the force density F_i / m_i (P1), whose consistent load is
  // M (F / m). The mass part of Eqs. 28-29 then answers it with dt F_i / (rho m_i), as the
  // lumped-mass rigidity step that computed F expects; M m^-1 keeps the net force and, on
  // this mesh (point-symmetric node patches), the torque of F.
  const Eigen::VectorXd& m = ops_->lumped_mass();
  load_x_ = ops_->mass() * fx.cwiseQuotient(m);
  load_y_ = ops_->mass() * fy.cwiseQuotient(m);
}

void FluidSolver::set_initial_velocity(const VelocityField& u0) {
  for (int n = 0; n < mesh_.n_nodes(); ++n) {
    if (dirichlet_[n]) continue;
    const auto xy = mesh_.node_coordinates(n);
    const auto v = u0(xy[0], xy[1]);
    ux_[n] = v[0];
    uy_[n] = v[1];
  }
  impose_walls();
}

FluidSample FluidSolver::sample(double x, double y) const {
  const PointLocation v = mesh_.locate(x, y);
  const PointLocation q = pressure_mesh_.locate(x, y);
  FluidSample s;
  for (int k = 0; k < 3; ++k) {
    s.u += v.weights[k] * ux_[v.nodes[k]];
    s.v += v.weights[k] * uy_[v.nodes[k]];
    s.p += q.weights[k] * p_[q.nodes[k]];
  }
  return s;
}

FluidState FluidSolver::state() const {
  return FluidState{ux_, uy_, p_, rheology_->state(), prev_x_, prev_y_};
}

void FluidSolver::set_state(const FluidState& s) {
  if (s.ux.size() != mesh_.n_nodes() || s.uy.size() != mesh_.n_nodes() ||
      s.p.size() != pressure_mesh_.n_nodes() || s.rheology.size() != rheology_->n_state_values() ||
      s.prev_ux.size() != s.prev_uy.size() ||
      (s.prev_ux.size() != 0 && (!bdf2_ || s.prev_ux.size() != mesh_.n_nodes()))) {
    throw std::invalid_argument(
        "FluidSolver::set_state: state sizes do not match this mesh "
        "and rheology (restart with the same fluid options)");
  }
  ux_ = s.ux;
  uy_ = s.uy;
  p_ = s.p;
  rheology_->set_state(s.rheology);
  prev_x_ = s.prev_ux;
  prev_y_ = s.prev_uy;
}

std::size_t FluidSolver::memory_bytes() const {
  std::size_t b = ops_->memory_bytes() + stokes_->memory_bytes();
  if (beta_block_) b += beta_block_->memory_bytes();
  b += sizeof(double) * static_cast<std::size_t>(prev_x_.size() + prev_y_.size());
  b += sizeof(double) * static_cast<std::size_t>(4 * mesh_.n_nodes() + pressure_mesh_.n_nodes());
  b += rheology_->memory_bytes();
  return b;
}

}  // namespace dlm::fluid
