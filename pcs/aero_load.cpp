#include "pcs/aero_load.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/binary_io.h"
#include "core/error.h"

namespace panto::pcs {

std::string ConstantAero::describe() const {
  std::ostringstream s;
  s << "constant [";
  for (int i = 0; i < f_.size(); ++i) s << (i ? ", " : "") << f_(i);
  s << "] N";
  return s.str();
}

void SettableAero::save(std::ostream& o) const { binary::write(o, f_); }

void SettableAero::load(std::istream& i) { binary::read(i, f_, f_.size()); }

void SumAero::forces(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  second_N_.resize(out.size());
  first_.forces(t, q, v, out);
  second_.forces(t, q, v, second_N_);
  out += second_N_;
}

Eigen::VectorXd SumAero::mean_forces(double t0, double t1, int dof) const {
  return first_.mean_forces(t0, t1, dof) + second_.mean_forces(t0, t1, dof);
}

void SumAero::commit(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  first_.commit(t, q, v);
  second_.commit(t, q, v);
}

void SumAero::start(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  first_.start(q, v);
  second_.start(q, v);
}

void SumAero::save(std::ostream& o) const {
  first_.save(o);
  second_.save(o);
}

void SumAero::load(std::istream& i) {
  first_.load(i);
  second_.load(i);
}

TableAero::TableAero(const CsvTable& table, const std::string& time_column,
                     const std::vector<std::string>& columns, double scale, double time_offset_s,
                     bool repeat, const std::string& source_name)
    : scale_(scale), offset_(time_offset_s), repeat_(repeat), source_(source_name) {
  time_ = table.column(time_column);
  if (time_.size() < 2)
    throw InputError(source_name + ": " + std::to_string(time_.size()) +
                     " rows: expected at least 2 for interpolation");
  for (std::size_t i = 1; i < time_.size(); ++i)
    if (!(time_[i] > time_[i - 1]))
      throw InputError(source_name + ": column '" + time_column + "' row " + std::to_string(i + 1) +
                       " = " + std::to_string(time_[i]) + ": time must increase strictly");
  for (const auto& c : columns) values_.push_back(c.empty() ? std::vector<double>{} : table.column(c));
}

double TableAero::map_time(double t) const {
  t += offset_;
  const double t0 = time_.front(), t1 = time_.back();
  if (repeat_) {
    const double T = t1 - t0;
    t = t0 + std::fmod(std::fmod(t - t0, T) + T, T);
  }
  return std::clamp(t, t0, t1);
}

void TableAero::forces(double t_s, const Eigen::VectorXd&, const Eigen::VectorXd&,
                       Eigen::VectorXd& out) const {
  const double t = map_time(t_s);
  // Walk from the last interval (calls come in time order), fall back to bisection.
  if (hint_ + 1 >= time_.size() || time_[hint_] > t) hint_ = 0;
  if (!(t >= time_[hint_] && t <= time_[hint_ + 1])) {
    if (hint_ + 2 < time_.size() && t >= time_[hint_ + 1] && t <= time_[hint_ + 2])
      ++hint_;
    else
      hint_ = std::size_t(std::max<long>(
          0, long(std::upper_bound(time_.begin(), time_.end(), t) - time_.begin()) - 1));
  }
  hint_ = std::min(hint_, time_.size() - 2);
  const double w = (t - time_[hint_]) / (time_[hint_ + 1] - time_[hint_]);
  for (std::size_t i = 0; i < values_.size() && i < std::size_t(out.size()); ++i)
    out(long(i)) = values_[i].empty()
                       ? 0.0
                       : scale_ * ((1 - w) * values_[i][hint_] + w * values_[i][hint_ + 1]);
}

Eigen::VectorXd TableAero::mean_forces(double t0, double t1, int dof) const {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(dof), f(dof);
  const int n = 4000;
  Eigen::VectorXd dummy = Eigen::VectorXd::Zero(dof);
  for (int i = 0; i < n; ++i) {
    f.setZero();
    forces(t0 + (t1 - t0) * (i + 0.5) / n, dummy, dummy, f);
    sum += f;
  }
  hint_ = 0;
  return sum / n;
}

double tube_cross_flow_lift_N(double rho, double d, double L, double cn, double theta, double ux, double uy) {
  const Eigen::Vector2d e(std::cos(theta), std::sin(theta)), U(ux, uy);
  const Eigen::Vector2d Un = U - U.dot(e) * e;
  return 0.5 * rho * d * L * cn * Un.norm() * Un.y();
}

FrameAero::FrameAero(AeroLoad& inner, const FrameAeroSettings& s, double speed, int lower_arm, int upper_frame,
                     double lower_angle, double upper_axis_angle, double lower_length, double upper_length)
    : inner_(inner), s_(s), speed_(speed) {
  index_[0] = lower_arm;
  index_[1] = upper_frame;
  angle_[0] = lower_angle;
  angle_[1] = upper_axis_angle;
  diameter_[0] = s.lower_arm_diameter_m;
  diameter_[1] = s.upper_frame_diameter_m;
  length_[0] = lower_length;
  length_[1] = upper_length;
}

double FrameAero::lift(int k, double vy) const {
  return tube_cross_flow_lift_N(s_.density_kg_per_m3, diameter_[k], length_[k], s_.normal_drag_coefficient, angle_[k],
                                -speed_, -vy);
}

void FrameAero::forces(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  inner_.forces(t, q, v, out);
  for (int k = 0; k < 2; ++k) out(index_[k]) += lift(k, v(index_[k]));
}

Eigen::VectorXd FrameAero::mean_forces(double t0, double t1, int dof) const {
  Eigen::VectorXd f = inner_.mean_forces(t0, t1, dof);
  for (int k = 0; k < 2; ++k) f(index_[k]) += lift(k, 0.0);
  return f;
}

void FrameAero::commit(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) { inner_.commit(t, q, v); }

void FrameAero::start(const Eigen::VectorXd& q, const Eigen::VectorXd& v) { inner_.start(q, v); }

void FrameAero::save(std::ostream& o) const { inner_.save(o); }

void FrameAero::load(std::istream& i) { inner_.load(i); }

Eigen::Vector2d FrameAero::lifts_at_rest_N() const { return {lift(0, 0.0), lift(1, 0.0)}; }

std::string FrameAero::describe() const {
  std::ostringstream o;
  const Eigen::Vector2d f = lifts_at_rest_N();
  o << inner_.describe() << " + quasi-steady frame lift (lower arm " << f(0) << " N, upper frame " << f(1)
    << " N at rest)";
  return o.str();
}

}  // namespace panto::pcs
