// Binary state for checkpoints: raw doubles (and ints) with a size prefix, read back exactly.
// In core so that every layer's state (the pcs simulator's, the flow solver's) writes alike.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace panto::binary {

inline void write(std::ostream& o, double v) { o.write(reinterpret_cast<const char*>(&v), sizeof v); }
inline void write(std::ostream& o, std::int64_t v) { o.write(reinterpret_cast<const char*>(&v), sizeof v); }
inline void write(std::ostream& o, const std::vector<double>& v) {
  write(o, std::int64_t(v.size()));
  o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
}
inline void write(std::ostream& o, const std::vector<Eigen::Vector2d>& v) {
  write(o, std::int64_t(v.size()));
  for (const auto& x : v) {
    write(o, x.x());
    write(o, x.y());
  }
}
inline void write(std::ostream& o, const std::vector<int>& v) {
  write(o, std::int64_t(v.size()));
  o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(int)));
}
inline void write(std::ostream& o, const Eigen::VectorXd& v) {
  write(o, std::int64_t(v.size()));
  o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size()) * std::streamsize(sizeof(double)));
}
inline void read(std::istream& i, double& v) {
  if (!i.read(reinterpret_cast<char*>(&v), sizeof v)) throw std::runtime_error("checkpoint truncated");
}
inline void read(std::istream& i, std::int64_t& v) {
  if (!i.read(reinterpret_cast<char*>(&v), sizeof v)) throw std::runtime_error("checkpoint truncated");
}
inline void read(std::istream& i, std::vector<double>& v, std::size_t expected) {
  std::int64_t n = 0;
  read(i, n);
  if (std::size_t(n) != expected)
    throw std::runtime_error("checkpoint holds " + std::to_string(n) + " values where the case has " +
                             std::to_string(expected) + ": it belongs to another grid");
  v.resize(expected);
  if (!i.read(reinterpret_cast<char*>(v.data()), std::streamsize(expected * sizeof(double))))
    throw std::runtime_error("checkpoint truncated");
}
inline void read(std::istream& i, std::vector<int>& v, std::size_t expected) {
  std::int64_t n = 0;
  read(i, n);
  if (std::size_t(n) != expected) throw std::runtime_error("checkpoint belongs to another grid");
  v.resize(expected);
  if (!i.read(reinterpret_cast<char*>(v.data()), std::streamsize(expected * sizeof(int))))
    throw std::runtime_error("checkpoint truncated");
}
inline void read(std::istream& i, std::vector<Eigen::Vector2d>& v, std::size_t expected) {
  std::int64_t n = 0;
  read(i, n);
  if (std::size_t(n) != expected) throw std::runtime_error("checkpoint belongs to another grid");
  v.resize(expected);
  for (auto& x : v) {
    read(i, x.x());
    read(i, x.y());
  }
}

/// `v` is resized to `expected`; a record of another size is refused before anything is read.
inline void read(std::istream& i, Eigen::VectorXd& v, Eigen::Index expected) {
  std::int64_t n = 0;
  read(i, n);
  if (n != std::int64_t(expected))
    throw std::runtime_error("checkpoint holds a vector of " + std::to_string(n) + " values where " +
                             std::to_string(expected) + " were expected: it belongs to another model");
  v.resize(expected);
  if (!i.read(reinterpret_cast<char*>(v.data()), std::streamsize(expected) * std::streamsize(sizeof(double))))
    throw std::runtime_error("checkpoint truncated");
}

/// A record's tag (a short name of what it holds), written before it so that a reader can
/// refuse a record of another kind.
inline void write_tag(std::ostream& o, const std::string& tag) {
  write(o, std::int64_t(tag.size()));
  o.write(tag.data(), std::streamsize(tag.size()));
}
/// Throws std::runtime_error "<what> (expected <tag>)" unless the next tag is `tag`.
inline void expect_tag(std::istream& i, const std::string& tag, const std::string& what) {
  std::int64_t n = 0;
  read(i, n);
  std::string got(std::size_t(n < 0 ? 0 : n > 64 ? 64 : n), '\0');
  if (n < 0 || n > 64 || !i.read(got.data(), std::streamsize(got.size())) || got != tag)
    throw std::runtime_error(what + " (expected " + tag + ")");
}

}  // namespace panto::binary
