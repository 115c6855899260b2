#include "ftcsim/core/simulate.hpp"

namespace ftcsim {

RunResult simulate(const Model& p) {
  NullObserver none;
  return simulate(p, none);
}

}  // namespace ftcsim
