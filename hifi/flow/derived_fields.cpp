#include "hifi/flow/derived_fields.h"

namespace panto::hifi {

void derived_fields(const std::vector<Eigen::Matrix2d>& G, std::vector<double>& vort, std::vector<double>& Q) {
  vort.resize(G.size());
  Q.resize(G.size());
  for (std::size_t c = 0; c < G.size(); ++c) {
    const Eigen::Matrix2d S = 0.5 * (G[c] + G[c].transpose());
    const Eigen::Matrix2d W = 0.5 * (G[c] - G[c].transpose());
    vort[c] = G[c](1, 0) - G[c](0, 1);
    Q[c] = 0.5 * ((W.array() * W.array()).sum() - (S.array() * S.array()).sum());
  }
}

}  // namespace panto::hifi
