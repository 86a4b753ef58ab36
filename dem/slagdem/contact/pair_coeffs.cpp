#include "slagdem/contact/pair_coeffs.hpp"

namespace slagdem::contact {

PairTable::PairTable(const Case& c) : n_(static_cast<int>(c.materials.size())) {
  table_.assign(static_cast<std::size_t>(n_ * n_), PairCoeffs{});
  set_.assign(static_cast<std::size_t>(n_ * n_), 0);
  for (const Interaction& in : c.interactions) {
    const int a = c.material_index(in.material_a);
    const int b = c.material_index(in.material_b);
    if (a < 0 || b < 0) continue;  // the case reader rejects this before we get here
    const PairCoeffs p = make_pair_coeffs(c.materials[static_cast<std::size_t>(a)],
                                          c.materials[static_cast<std::size_t>(b)], in);
    table_[static_cast<std::size_t>(a * n_ + b)] = p;
    table_[static_cast<std::size_t>(b * n_ + a)] = p;
    set_[static_cast<std::size_t>(a * n_ + b)] = set_[static_cast<std::size_t>(b * n_ + a)] = 1;
  }
}

}  // namespace slagdem::contact
