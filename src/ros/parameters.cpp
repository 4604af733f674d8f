// iaco3d ROS front end — the parameter loader: one visitor over the Options tables.
#include "parameters.hpp"

#include <XmlRpcValue.h>
#include <ros/param.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace iaco3d::ros1 {
namespace {

std::string typeName(const XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return "a boolean";
    case XmlRpc::XmlRpcValue::TypeInt: return "an integer";
    case XmlRpc::XmlRpcValue::TypeDouble: return "a number";
    case XmlRpc::XmlRpcValue::TypeString: return "a string";
    case XmlRpc::XmlRpcValue::TypeArray: return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct: return "a dictionary";
    default: return "of an unsupported type";
  }
}

std::string text(XmlRpc::XmlRpcValue& v) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString)
    return "'" + static_cast<std::string>(v) + "'";
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return yamlNumber(static_cast<double>(v));
  std::ostringstream os;
  v.write(os);
  return os.str();
}

/// Reads one table field from the parameter server (when set) and checks it against its
/// FieldInfo; the error names the resolved parameter, its value and what is allowed.
class Reader {
 public:
  explicit Reader(const ros::NodeHandle& pnh) : pnh_(pnh) {}

  template <class T>
  void operator()(T& value, const FieldInfo& f) const {
    const std::string name = parameterName(f.name);
    const std::string full = pnh_.resolveName(name);
    XmlRpc::XmlRpcValue x;
    if (!pnh_.getParam(name, x)) {
      check(value, f, full);  // the default must pass too
      return;
    }
    const auto bad = [&](const std::string& want) {
      return InvalidInput("parameter " + full + " = " + text(x) + " is " + typeName(x) +
                          "; expected " + want);
    };
    using Type = XmlRpc::XmlRpcValue::Type;
    const Type t = x.getType();
    if constexpr (std::is_same_v<T, bool>) {
      if (t != Type::TypeBoolean) throw bad("true or false");
      value = static_cast<bool>(x);
    } else if constexpr (std::is_enum_v<T>) {
      std::string allowed;
      for (std::size_t i = 0; i < f.choices.size(); ++i)
        allowed += std::string(i ? ", " : "") + f.choices[i];
      if (t != Type::TypeString) throw bad("one of " + allowed);
      const std::string s = x;
      const auto it = std::find(f.choices.begin(), f.choices.end(), s);
      if (it == f.choices.end())
        throw InvalidInput("parameter " + full + " = '" + s + "' is not allowed: allowed " +
                           allowed);
      value = T(it - f.choices.begin());
    } else if constexpr (std::is_integral_v<T>) {
      // XmlRpc integers have 32 bits: a 64-bit option (the seed) also takes a string of digits.
      constexpr bool wide = sizeof(T) > sizeof(int);
      if (wide && t == Type::TypeString) {
        value = parseWhole<T>(static_cast<std::string>(x), full, f);
        check(value, f, full);
        return;
      }
      if (t != Type::TypeInt)
        throw bad("a whole number in " + range(f) +
                  (wide ? " (a quoted string of digits for values above 2147483647)" : ""));
      const int i = x;
      if (i < f.min || i > f.max || (std::is_unsigned_v<T> && i < 0))
        throw outOfRange(full, std::to_string(i), f);
      value = T(i);
    } else {
      double d;
      if (t == Type::TypeInt)
        d = static_cast<int>(x);
      else if (t == Type::TypeDouble)
        d = static_cast<double>(x);
      else
        throw bad("a number in " + range(f));
      value = T(d);
    }
    check(value, f, full);
  }

 private:
  static std::string range(const FieldInfo& f) {
    return yamlNumber(f.min) + " .. " + yamlNumber(f.max) +
           (f.unit[0] ? std::string(" ") + f.unit : "");
  }
  static InvalidInput outOfRange(const std::string& full, const std::string& v,
                                 const FieldInfo& f) {
    return InvalidInput("parameter " + full + " = " + v + " is out of range: allowed " + range(f) +
                        " (" + f.help + ")");
  }
  /// A whole number written as a string of decimal digits (all 64 bits of a seed).
  template <class T>
  static T parseWhole(const std::string& s, const std::string& full, const FieldInfo& f) {
    const bool digits = !s.empty() && s.size() <= 20 && std::all_of(s.begin(), s.end(), [](char c) {
      return c >= '0' && c <= '9';
    });
    unsigned long long u = 0;
    try {
      if (digits) u = std::stoull(s);
    } catch (const std::out_of_range&) {
      throw outOfRange(full, "'" + s + "'", f);
    }
    if (!digits)
      throw InvalidInput("parameter " + full + " = '" + s +
                         "' is not a whole number: expected decimal digits in " + range(f));
    if (u > std::numeric_limits<T>::max()) throw outOfRange(full, "'" + s + "'", f);
    return T(u);
  }
  template <class T>
  static void check(const T& value, const FieldInfo& f, const std::string& full) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      // Integers compare in long double: exact for 64-bit seeds next to the bound.
      using Wide = std::conditional_t<std::is_integral_v<T>, long double, double>;
      const Wide v = Wide(value);
      if (std::isnan(v) || v < Wide(f.min) || v > Wide(f.max))
        throw outOfRange(full, std::is_integral_v<T> ? std::to_string(value) : yamlNumber(v), f);
    }
  }

  const ros::NodeHandle& pnh_;
};

std::set<std::string> knownNames() {
  std::set<std::string> names{"map_file",          "frame_id", "grid_frame", "map_origin",
                              "robot_frame",       "spacing",  "preset",     "currents_file",
                              "test_inject_fault", "depart"};
  const auto add = [&names](const auto&, const FieldInfo& f) {
    names.insert(parameterName(f.name));
  };
  NodeOptions().visit(add);
  BathymetryOptions().visit(add);
  PlannerOptions().visit(add);
  RefineOptions().visit(add);
  VehicleOptions().visit(add);
  CurrentsFileOptions().visit(add);
#ifdef IACO3D_HAVE_OCTOMAP
  OctomapOptions o;
  visitOctomapOwn(o, add);
#endif
  return names;
}

/// Reads a frame name (when set): a non-empty string, a leading '/' dropped (tf2 names have none).
void readFrame(const ros::NodeHandle& pnh, const char* name, std::string& out) {
  XmlRpc::XmlRpcValue x;
  if (!pnh.getParam(name, x)) return;
  if (x.getType() != XmlRpc::XmlRpcValue::TypeString || static_cast<std::string>(x).empty() ||
      static_cast<std::string>(x) == "/")
    throw InvalidInput("parameter " + pnh.resolveName(name) + " = " + text(x) + " is " +
                       (x.getType() == XmlRpc::XmlRpcValue::TypeString ? "empty" : typeName(x)) +
                       "; expected a frame name");
  out = static_cast<std::string>(x);
  if (out[0] == '/') out.erase(0, 1);
}

/// Reads [] or a list of three finite numbers (positive ones when `positive`).
std::vector<double> readTriple(const ros::NodeHandle& pnh, const char* name, const char* what,
                               bool positive) {
  std::vector<double> out;
  XmlRpc::XmlRpcValue x;
  if (!pnh.getParam(name, x)) return out;
  const auto bad = [&] {
    return InvalidInput("parameter " + pnh.resolveName(name) + " = " + text(x) +
                        " is invalid: expected [] or a list of three " +
                        (positive ? "numbers " : "finite numbers ") + what);
  };
  if (x.getType() != XmlRpc::XmlRpcValue::TypeArray || (x.size() != 0 && x.size() != 3))
    throw bad();
  for (int n = 0; n < x.size(); ++n) {
    double d;
    if (x[n].getType() == XmlRpc::XmlRpcValue::TypeInt)
      d = static_cast<int>(x[n]);
    else if (x[n].getType() == XmlRpc::XmlRpcValue::TypeDouble)
      d = static_cast<double>(x[n]);
    else
      throw bad();
    if (!std::isfinite(d) || (positive && !(d > 0))) throw bad();
    out.push_back(d);
  }
  return out;
}

/// ~start_from_odom true is ~start_source odom; with another explicit source it is a conflict.
void checkStartSource(const ros::NodeHandle& pnh, NodeOptions& n) {
  if (!n.start_from_odom) return;
  if (n.start_source != StartSource::kAuto && n.start_source != StartSource::kOdom)
    throw InvalidInput("parameter " + pnh.resolveName("start_from_odom") +
                       " = true conflicts with " + pnh.resolveName("start_source") + " = '" +
                       (n.start_source == StartSource::kTopic ? "topic" : "tf") +
                       "': set only start_source (auto, topic, odom or tf)");
  n.start_source = StartSource::kOdom;
}

}  // namespace

Config readParameters(const ros::NodeHandle& pnh) {
  Config c;
  const auto readString = [&pnh](const char* name, std::string& out) {
    XmlRpc::XmlRpcValue x;
    if (!pnh.getParam(name, x)) return;
    if (x.getType() != XmlRpc::XmlRpcValue::TypeString)
      throw InvalidInput("parameter " + pnh.resolveName(name) + " = " + text(x) + " is " +
                         typeName(x) + "; expected a string");
    out = static_cast<std::string>(x);
  };
  readString("map_file", c.map_file);
  readString("currents_file", c.currents_file);
  readString("preset", c.preset);
  {
    XmlRpc::XmlRpcValue x;
    if (pnh.getParam("test_inject_fault", x)) {
      if (x.getType() != XmlRpc::XmlRpcValue::TypeBoolean)
        throw InvalidInput("parameter " + pnh.resolveName("test_inject_fault") + " = " + text(x) +
                           " is " + typeName(x) + "; expected true or false (tests only)");
      c.test_inject_fault = static_cast<bool>(x);
    }
  }
  try {  // the preset first: the planner parameters below override single options of it
    c.planner = preset(c.preset);
  } catch (const InvalidInput&) {
    std::string allowed;
    for (const std::string& n : presetNames()) allowed += (allowed.empty() ? "" : ", ") + n;
    throw InvalidInput("parameter " + pnh.resolveName("preset") + " = '" + c.preset +
                       "' is not allowed: allowed " + allowed);
  }
  readFrame(pnh, "frame_id", c.node.frame_id);
  readFrame(pnh, "grid_frame", c.node.grid_frame);
  readFrame(pnh, "robot_frame", c.node.robot_frame);
  c.node.spacing = readTriple(pnh, "spacing", "[dx, dy, dz] > 0 m", true);
  c.node.map_origin = readTriple(pnh, "map_origin", "[x, y, z] in grid_frame [m]", false);
  if (c.node.frame_id == c.node.grid_frame && !c.node.map_origin.empty() &&
      (c.node.map_origin[0] != 0 || c.node.map_origin[1] != 0 || c.node.map_origin[2] != 0))
    throw InvalidInput("parameter " + pnh.resolveName("map_origin") +
                       " must be [] or [0, 0, 0] when frame_id and grid_frame are both '" +
                       c.node.frame_id + "' (the two frames are then one)");

  const Reader read(pnh);
  c.node.visit(read);
  c.map.visit(read);
#ifdef IACO3D_HAVE_OCTOMAP
  visitOctomapOwn(c.octomap, read);
  c.octomap.clearance = c.map.clearance;
#endif
  c.planner.visit(read);
  c.refine.visit(read);
  c.vehicle.visit(read);
  c.currents.visit(read);
  checkStartSource(pnh, c.node);
  try {  // cross-field rules (e.g. IACO needs two ants)
    PlannerOptions check = c.planner;
    check.validate();
    RefineOptions refine = c.refine;
    refine.validate();
    VehicleOptions vehicle = c.vehicle;
    vehicle.validate();
    CurrentsFileOptions currents = c.currents;
    currents.validate();
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("parameters in ") + pnh.getNamespace() + ": " + e.what());
  }
  return c;
}

std::vector<std::string> unknownParameters(const ros::NodeHandle& pnh) {
  std::vector<std::string> all, out;
  if (!ros::param::getParamNames(all)) return out;
  const std::string prefix = pnh.getNamespace() + "/";
  const std::set<std::string> known = knownNames();
  for (const std::string& p : all) {
    if (p.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = p.substr(prefix.size());
    if (rest.find('/') != std::string::npos) continue;  // a child namespace, not ours
    if (!known.count(rest)) out.push_back(p);
  }
  return out;
}

}  // namespace iaco3d::ros1
