#pragma once
/// \file field_reader.h
/// \brief Typed reading of YAML fields with yaml-cpp's own marks: every error
///        reads "SOURCE:LINE: FIELD: problem" (LINE 1-based, left out when the
///        node has no mark), e.g. "m.yaml:5: vehicles[0].speed: must be a number, got 'fast'".
///
/// The one line-aware YAML reader of the C++ side (dhrta's mission_io, auv_sim's
/// mission loader); header only, no ROS.

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <yaml-cpp/yaml.h>

namespace dhrta_yaml
{

/// A field that is missing or of the wrong type; what() is "SOURCE:LINE: FIELD: problem".
class FieldError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Reads the fields of one YAML document named `source` in messages.
class FieldReader
{
public:
  explicit FieldReader(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  /// 1-based line of `n`, 0 when it has no mark (an absent node).
  static int line(const YAML::Node& n) { return n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

  /// "SOURCE:LINE: FIELD: problem" (no LINE when `at` has none).
  std::string where(const YAML::Node& at, const std::string& field, const std::string& problem) const
  {
    const int l = line(at);
    return source_ + (l > 0 ? ":" + std::to_string(l) : std::string()) + ": " + field + ": " + problem;
  }

  /// \throws FieldError at `at`.
  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& problem) const
  {
    throw FieldError(where(at, field, problem));
  }

  /// A scalar `T` (yaml-cpp's conversion); `what` names the type in the error: "must be <what>, got '...'".
  template <typename T>
  T scalar(const YAML::Node& n, const std::string& field, const std::string& what) const
  {
    if (!n.IsScalar())
      fail(n, field, "must be " + what);
    T v{};
    if (!YAML::convert<T>::decode(n, v))
      fail(n, field, "must be " + what + ", got '" + n.Scalar() + "'");
    return v;
  }

  /// A scalar number (NaN and infinities included: see finite()).
  double number(const YAML::Node& n, const std::string& field) const { return scalar<double>(n, field, "a number"); }

  /// A finite scalar number.
  double finite(const YAML::Node& n, const std::string& field) const
  {
    const double v = number(n, field);
    if (std::isnan(v))
      fail(n, field, "is NaN");
    if (std::isinf(v))
      fail(n, field, "is infinite");
    return v;
  }

  long integer(const YAML::Node& n, const std::string& field) const { return scalar<long>(n, field, "an integer"); }

  bool boolean(const YAML::Node& n, const std::string& field) const
  {
    return scalar<bool>(n, field, "true or false");
  }

  std::string string(const YAML::Node& n, const std::string& field) const
  {
    if (!n.IsScalar())
      fail(n, field, "must be a string");
    return n.Scalar();
  }

private:
  std::string source_;
};

}  // namespace dhrta_yaml
