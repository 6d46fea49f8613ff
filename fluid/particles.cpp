#include "fluid/particles.hpp"

#include <fmt/format.h>

namespace gannet::fluid {

namespace {
template <class T>
void keep_where(std::vector<T>& v, const std::vector<char>& keep) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (keep[i]) v[k++] = v[i];
  v.resize(k);
}
template <class T>
void reorder(std::vector<T>& v, const std::vector<std::size_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
}  // namespace

void Particles::compact(const std::vector<char>& keep) {
  keep_where(x, keep), keep_where(y, keep), keep_where(vx, keep), keep_where(vy, keep);
  keep_where(p, keep), keep_where(volume, keep), keep_where(dilatation, keep);
  keep_where(mass, keep), keep_where(flags, keep), keep_where(id, keep);
}

void Particles::permute(const std::vector<std::size_t>& order) {
  reorder(x, order), reorder(y, order), reorder(vx, order), reorder(vy, order);
  reorder(p, order), reorder(volume, order), reorder(dilatation, order);
  reorder(mass, order), reorder(flags, order), reorder(id, order);
}

std::string where(double x, double y) {
  return fmt::format("({:.6g}, {:.6g}) m", x, y);
}

}  // namespace gannet::fluid
