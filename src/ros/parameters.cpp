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
  std::set<std::string> names{"map_file", "frame_id", "spacing", "preset"};
  const auto add = [&names](const auto&, const FieldInfo& f) {
    names.insert(parameterName(f.name));
  };
  NodeOptions().visit(add);
  BathymetryOptions().visit(add);
  PlannerOptions().visit(add);
  RefineOptions().visit(add);
#ifdef IACO3D_HAVE_OCTOMAP
  OctomapOptions o;
  visitOctomapOwn(o, add);
#endif
  return names;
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
  readString("preset", c.preset);
  try {  // the preset first: the planner parameters below override single options of it
    c.planner = preset(c.preset);
  } catch (const InvalidInput&) {
    std::string allowed;
    for (const std::string& n : presetNames()) allowed += (allowed.empty() ? "" : ", ") + n;
    throw InvalidInput("parameter " + pnh.resolveName("preset") + " = '" + c.preset +
                       "' is not allowed: allowed " + allowed);
  }
  readString("frame_id", c.node.frame_id);
  if (c.node.frame_id.empty())
    throw InvalidInput("parameter " + pnh.resolveName("frame_id") +
                       " is empty; expected a frame name");
  if (!c.node.frame_id.empty() && c.node.frame_id[0] == '/') c.node.frame_id.erase(0, 1);

  XmlRpc::XmlRpcValue sp;
  if (pnh.getParam("spacing", sp)) {
    const std::string full = pnh.resolveName("spacing");
    const auto bad = [&] {
      return InvalidInput("parameter " + full + " = " + text(sp) +
                          " is invalid: expected [] or a list of three numbers [dx, dy, dz] > 0 m");
    };
    if (sp.getType() != XmlRpc::XmlRpcValue::TypeArray || (sp.size() != 0 && sp.size() != 3))
      throw bad();
    for (int n = 0; n < sp.size(); ++n) {
      double d;
      if (sp[n].getType() == XmlRpc::XmlRpcValue::TypeInt)
        d = static_cast<int>(sp[n]);
      else if (sp[n].getType() == XmlRpc::XmlRpcValue::TypeDouble)
        d = static_cast<double>(sp[n]);
      else
        throw bad();
      if (!(d > 0) || !std::isfinite(d)) throw bad();
      c.node.spacing.push_back(d);
    }
  }

  const Reader read(pnh);
  c.node.visit(read);
  c.map.visit(read);
#ifdef IACO3D_HAVE_OCTOMAP
  visitOctomapOwn(c.octomap, read);
  c.octomap.clearance = c.map.clearance;
#endif
  c.planner.visit(read);
  c.refine.visit(read);
  try {  // cross-field rules (e.g. IACO needs two ants)
    PlannerOptions check = c.planner;
    check.validate();
    RefineOptions refine = c.refine;
    refine.validate();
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
