#include "coupling/iqn_ils.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <deque>
#include <vector>

#include "common/error.hpp"
#include "common/serial.hpp"

namespace gannet::coupling {

namespace {
using Vector = Eigen::VectorXd;
using ConstMap = Eigen::Map<const Eigen::VectorXd>;
}  // namespace

/// The columns, newest first, each tagged with the step it comes from; and this step's last pair.
struct IqnIls::Columns {
  struct Column {
    Vector v;   ///< residual difference r_{i+1} - r_i
    Vector w;   ///< output difference H(x_{i+1}) - H(x_i)
    long step;  ///< the step it was made in
  };
  std::deque<Column> list;
  Vector last_r, last_h;
  bool has_last = false;
};

IqnIls::IqnIls(const IqnIlsDef& def) : def_(def), columns_(std::make_unique<Columns>()) {
  GANNET_ASSERT(def.initial_omega > 0.0 && def.initial_omega <= 1.0);
  GANNET_ASSERT(def.reuse >= 0 && def.filter > 0.0 && def.filter < 1.0);
}

IqnIls::~IqnIls() = default;

std::size_t IqnIls::columns() const {
  return columns_->list.size();
}

void IqnIls::begin_step() {
  columns_->has_last = false;
}

void IqnIls::record(const InterfaceVector& x, const InterfaceVector& h) {
  GANNET_ASSERT(x.size() == h.size());
  Columns& c = *columns_;
  const ConstMap hx(h.data(), static_cast<Eigen::Index>(h.size()));
  const ConstMap xx(x.data(), static_cast<Eigen::Index>(x.size()));
  Vector r = hx - xx;
  if (c.has_last) {
    GANNET_ASSERT(c.last_r.size() == r.size());
    Vector v = r - c.last_r;
    // A zero difference (the same iterate twice) carries no information.
    if (v.squaredNorm() > 0.0) c.list.push_front({std::move(v), hx - c.last_h, step_});
  }
  c.last_r = std::move(r);
  c.last_h = hx;
  c.has_last = true;
}

/// The QR decomposition of V, newest column first, by modified Gram-Schmidt (twice, for
/// orthogonality); the QR2 filter drops, from the list, each column whose part orthogonal to
/// the newer ones is under `filter` times its norm.
struct IqnIls::Factors {
  std::vector<Vector> q;         ///< orthonormal columns
  std::vector<Vector> r;         ///< columns of R, upper triangular: r[j].size() == j + 1
  std::vector<const Vector*> w;  ///< the W column of each kept V column
};

IqnIls::Factors IqnIls::factor() {
  Factors f;
  auto& list = columns_->list;
  // Columns are dropped after the pass: erasing from a deque during it would move the columns
  // whose W the factors already point at.
  std::vector<char> keep(list.size(), 0);
  for (std::size_t k = 0; k < list.size(); ++k) {
    Vector u = list[k].v;
    const double size = u.norm();
    Vector coef = Vector::Zero(static_cast<Eigen::Index>(f.q.size()) + 1);
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t j = 0; j < f.q.size(); ++j) {
        const double d = f.q[j].dot(u);
        u -= d * f.q[j];
        coef[static_cast<Eigen::Index>(j)] += d;
      }
    const double rest = u.norm();
    if (!(rest >= def_.filter * size) || !std::isfinite(rest)) {
      ++dropped_;
      continue;
    }
    coef[static_cast<Eigen::Index>(f.q.size())] = rest;
    f.q.push_back(u / rest);
    f.r.push_back(std::move(coef));
    keep[k] = 1;
  }
  std::deque<Columns::Column> kept;
  for (std::size_t k = 0; k < list.size(); ++k)
    if (keep[k]) kept.push_back(std::move(list[k]));
  list.swap(kept);
  for (const Columns::Column& c : list) f.w.push_back(&c.w);
  return f;
}

InterfaceVector IqnIls::next(const InterfaceVector& x, const InterfaceVector& h) {
  record(x, h);
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  const Vector& r = columns_->last_r;
  const Factors f = factor();

  InterfaceVector out(x.size());
  Eigen::Map<Vector> next(out.data(), n);
  if (f.q.empty()) {  // no column yet: plain relaxation
    next = ConstMap(x.data(), n) + def_.initial_omega * r;
    return out;
  }
  // c = argmin |V c + r| = -R^{-1} Q^T r, by back substitution.
  const std::size_t m = f.q.size();
  Vector c(static_cast<Eigen::Index>(m));
  for (std::size_t i = 0; i < m; ++i) c[static_cast<Eigen::Index>(i)] = -f.q[i].dot(r);
  for (std::size_t i = m; i-- > 0;) {
    double s = c[static_cast<Eigen::Index>(i)];
    for (std::size_t j = i + 1; j < m; ++j)
      s -= f.r[j][static_cast<Eigen::Index>(i)] * c[static_cast<Eigen::Index>(j)];
    c[static_cast<Eigen::Index>(i)] = s / f.r[i][static_cast<Eigen::Index>(i)];
  }
  next = ConstMap(h.data(), n);
  for (std::size_t j = 0; j < m; ++j) next += c[static_cast<Eigen::Index>(j)] * *f.w[j];
  return out;
}

void IqnIls::end_step(const InterfaceVector& x, const InterfaceVector& h) {
  record(x, h);
  Columns& c = *columns_;
  c.has_last = false;
  ++step_;
  // Keep the columns of the last `reuse` steps, filtered.
  while (!c.list.empty() && c.list.back().step < step_ - def_.reuse) c.list.pop_back();
  factor();
}

namespace {
std::vector<double> to_std(const Vector& v) {
  return {v.data(), v.data() + v.size()};
}
Vector from_std(const std::vector<double>& v) {
  return ConstMap(v.data(), static_cast<Eigen::Index>(v.size()));
}
}  // namespace

void IqnIls::write_state(serial::Writer& out) const {
  const Columns& c = *columns_;
  out("columns", static_cast<std::uint64_t>(c.list.size()));
  for (const Columns::Column& column : c.list)
    out("v", to_std(column.v)), out("w", to_std(column.w)), out("step", column.step);
  out("last_r", to_std(c.last_r)), out("last_h", to_std(c.last_h)), out("has_last", c.has_last);
  out("step", step_), out("dropped", static_cast<std::uint64_t>(dropped_));
}

void IqnIls::read_state(serial::Reader& in) {
  Columns& c = *columns_;
  std::uint64_t count = 0;
  in("columns", count);
  if (count > in.left()) in.fail("IQN-ILS: more columns than the checkpoint holds");
  c.list.clear();
  for (std::uint64_t k = 0; k < count; ++k) {
    std::vector<double> v, w;
    long step = 0;
    in("v", v), in("w", w), in("step", step);
    if (v.size() != w.size()) in.fail("IQN-ILS: a column's V and W differ in length");
    c.list.push_back({from_std(v), from_std(w), step});
  }
  std::vector<double> r, h;
  std::uint64_t dropped = 0;
  in("last_r", r), in("last_h", h), in("has_last", c.has_last);
  in("step", step_), in("dropped", dropped);
  c.last_r = from_std(r), c.last_h = from_std(h);
  dropped_ = static_cast<std::size_t>(dropped);
}

void IqnIls::reset() {
  columns_->list.clear();
  columns_->has_last = false;
}

}  // namespace gannet::coupling
