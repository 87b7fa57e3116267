#include "io/Checkpoint.hpp"

#include <filesystem>
#include <map>
#include <set>

#include "io/ConfigError.hpp"
#include "io/Hdf5.hpp"
#include "io/JsonReader.hpp"
#include "io/RunRecord.hpp"

namespace dlm::io {

namespace {

using namespace hdf5;

void put(hid_t g, const char* name, const Eigen::VectorXd& v) {
  write_doubles(g, name, v.data(), {static_cast<hsize_t>(v.size())});
}
void put(hid_t g, const char* name, const Eigen::Matrix2Xd& m) {  // column-major 2 x N = [N, 2]
  write_doubles(g, name, m.data(), {static_cast<hsize_t>(m.cols()), 2});
}
Eigen::VectorXd get_vector(hid_t g, const char* name) {
  const auto v = read_doubles(g, name);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
Eigen::Matrix2Xd get_matrix(hid_t g, const char* name) {
  const auto v = read_doubles(g, name);
  return Eigen::Map<const Eigen::Matrix2Xd>(v.data(), 2, static_cast<Eigen::Index>(v.size() / 2));
}

void flatten(const Json& j, const std::string& path, std::map<std::string, std::string>& out) {
  if (j.is_object()) {
    for (const auto& item : j.items()) flatten(item.value(), path + "/" + item.key(), out);
  } else if (j.is_array() && !j.empty() && (j[0].is_object() || j[0].is_array())) {
    for (std::size_t i = 0; i < j.size(); ++i) flatten(j[i], path + "/" + std::to_string(i), out);
  } else {
    out[path] = j.dump();
  }
}

}  // namespace

void write_checkpoint(const std::string& path, const coupler::SceneState& s,
                      const std::string& resolved_json) {
  quiet_errors();
  const std::string tmp = path + ".tmp";
  {
    const File file(
        check(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create " + tmp));
    write_string(file.id(), "scene", resolved_json);
    write_string(file.id(), "version", version_string());
    const Group g = create_group(file.id(), "state");
    write_attribute(g.id(), "step", static_cast<long long>(s.step));
    write_attribute(g.id(), "time", s.time);
    write_attribute(g.id(), "first_step", static_cast<long long>(s.first_step));
    write_attribute(g.id(), "dry_time", s.dry_time);
    write_attribute(g.id(), "dry_step", static_cast<long long>(s.dry_step));
    write_attribute(g.id(), "dry_initial_energy", s.dry_initial_energy);
    write_attribute(g.id(), "energy_reference", s.energy_reference);
    put(g.id(), "fluid_ux", s.fluid.ux);
    put(g.id(), "fluid_uy", s.fluid.uy);
    put(g.id(), "fluid_p", s.fluid.p);
    write_doubles(g.id(), "fluid_rheology", s.fluid.rheology.data(), {s.fluid.rheology.size()});
    if (s.fluid.prev_ux.size() > 0) {  // u^{n-1} of fluid.time_scheme "bdf2"
      put(g.id(), "fluid_prev_ux", s.fluid.prev_ux);
      put(g.id(), "fluid_prev_uy", s.fluid.prev_uy);
    }
    put(g.id(), "x", s.x);
    put(g.id(), "u", s.u);
    put(g.id(), "u_prev", s.u_prev);
    put(g.id(), "theta", s.theta);
    put(g.id(), "omega", s.omega);
    put(g.id(), "omega_prev", s.omega_prev);
    if (!s.contact_impulses.empty())
      write_doubles(g.id(), "contact_impulses", s.contact_impulses.data(),
                    {s.contact_impulses.size()});
    if (s.hydrodynamic_loads.cols() > 0)  // column-major 3 x N = [N, 3]
      write_doubles(g.id(), "hydrodynamic_loads", s.hydrodynamic_loads.data(),
                    {static_cast<hsize_t>(s.hydrodynamic_loads.cols()), 3});
    check(H5Fflush(file.id(), H5F_SCOPE_GLOBAL), "flush " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

Checkpoint read_checkpoint(const std::string& path) {
  quiet_errors();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ConfigError(path, "--restart", "no such checkpoint file");
  try {
    const File file(check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path));
    Checkpoint c;
    c.resolved_json = read_string(file.id(), "scene");
    c.version = read_string(file.id(), "version");
    const Group g(check(H5Gopen2(file.id(), "state", H5P_DEFAULT), "open /state"));
    auto& s = c.state;
    s.step = read_int_attribute(g.id(), "step");
    s.time = read_double_attribute(g.id(), "time");
    s.first_step = read_int_attribute(g.id(), "first_step") != 0;
    s.dry_time = read_double_attribute(g.id(), "dry_time");
    s.dry_step = read_int_attribute(g.id(), "dry_step");
    s.dry_initial_energy = read_double_attribute(g.id(), "dry_initial_energy");
    s.energy_reference = read_double_attribute(g.id(), "energy_reference");
    s.fluid.ux = get_vector(g.id(), "fluid_ux");
    s.fluid.uy = get_vector(g.id(), "fluid_uy");
    s.fluid.p = get_vector(g.id(), "fluid_p");
    s.fluid.rheology = read_doubles(g.id(), "fluid_rheology");
    if (exists(g.id(), "fluid_prev_ux")) {
      s.fluid.prev_ux = get_vector(g.id(), "fluid_prev_ux");
      s.fluid.prev_uy = get_vector(g.id(), "fluid_prev_uy");
    }
    s.x = get_matrix(g.id(), "x");
    s.u = get_matrix(g.id(), "u");
    s.u_prev = get_matrix(g.id(), "u_prev");
    s.theta = get_vector(g.id(), "theta");
    s.omega = get_vector(g.id(), "omega");
    s.omega_prev = get_vector(g.id(), "omega_prev");
    if (exists(g.id(), "contact_impulses"))
      s.contact_impulses = read_doubles(g.id(), "contact_impulses");
    if (exists(g.id(), "hydrodynamic_loads")) {  // output only; absent in older checkpoints
      const std::vector<double> l = read_doubles(g.id(), "hydrodynamic_loads");
      s.hydrodynamic_loads =
          Eigen::Map<const Eigen::Matrix3Xd>(l.data(), 3, static_cast<Eigen::Index>(l.size() / 3));
    }
    return c;
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const ConfigError*>(&e)) throw;
    throw ConfigError(path, "--restart",
                      std::string("not a readable dlmfd checkpoint (") + e.what() + ")");
  }
}

std::vector<std::string> restart_differences(const std::string& saved_json,
                                             const std::string& current_json) {
  std::map<std::string, std::string> a, b;
  flatten(Json::parse(saved_json), "", a);
  flatten(Json::parse(current_json), "", b);
  auto ignored = [](const std::string& p) {
    return p == "/time/end" || p == "/name" || p == "/description" || p.rfind("/output", 0) == 0;
  };
  std::set<std::string> keys;
  for (const auto& [k, v] : a) keys.insert(k);
  for (const auto& [k, v] : b) keys.insert(k);
  std::vector<std::string> out;
  for (const auto& k : keys) {
    if (ignored(k)) continue;
    const auto ia = a.find(k), ib = b.find(k);
    const std::string va = ia == a.end() ? "(absent)" : ia->second;
    const std::string vb = ib == b.end() ? "(absent)" : ib->second;
    if (va != vb) out.push_back(k + ": checkpoint " + va + ", scene " + vb);
  }
  return out;
}

}  // namespace dlm::io
