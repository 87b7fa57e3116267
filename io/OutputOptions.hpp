#pragma once
/// \file OutputOptions.hpp
/// What a run writes and how often (scene section `output`).

#include <array>
#include <string>
#include <vector>

namespace dlm::io {

/// A straight line of `n` equally spaced sample points from `from` to `to` (cm); each output
/// step appends `t,x,y,u,v,p` rows to `probes/<name>.csv`.
struct ProbeOptions {
  std::string name;
  std::array<double, 2> from{0.0, 0.0};  ///< cm
  std::array<double, 2> to{0.0, 0.0};    ///< cm
  int n = 129;
};

struct OutputOptions {
  std::string dir;  ///< output folder; empty: runs/<scene name>
  int every = 10;   ///< write output every this many time steps
  /// Write checkpoint.h5 at the outputs whose step is a multiple of this (0: at every output);
  /// always at the end of a run and when it is stopped.
  int checkpoint_every = 0;
  std::vector<std::string> fields{"velocity", "pressure"};  ///< HDF5 fields to write
  std::vector<ProbeOptions> probes;
};

}  // namespace dlm::io
