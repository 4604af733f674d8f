// iaco3d ROS front end — dynamic_reconfigure served from the Options tables (see reconfigure.hpp).
#include "reconfigure.hpp"

#include <dynamic_reconfigure/BoolParameter.h>
#include <dynamic_reconfigure/DoubleParameter.h>
#include <dynamic_reconfigure/IntParameter.h>
#include <dynamic_reconfigure/StrParameter.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <type_traits>

namespace iaco3d::ros1 {
namespace {

namespace dr = dynamic_reconfigure;

/// An integer option goes out as a dynamic_reconfigure int when its range fits 32 bits.
bool fitsInt32(const FieldInfo& f) { return f.min >= double(INT_MIN) && f.max <= double(INT_MAX); }

/// The dynamic_reconfigure type of a field: "bool", "int", "double" or "str".
template <class T>
const char* typeOf(const FieldInfo& f) {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  if constexpr (std::is_enum_v<T>) return "str";
  if constexpr (std::is_integral_v<T>) return fitsInt32(f) ? "int" : "str";
  return "double";
}

std::string choicesText(const FieldInfo& f) {
  std::string s;
  for (std::size_t i = 0; i < f.choices.size(); ++i) s += std::string(i ? ", " : "") + f.choices[i];
  return s;
}

/// rqt_reconfigure's and dynparam's enum description (a Python literal) of an enum field.
std::string enumEditMethod(const FieldInfo& f) {
  std::string e = "{'enum': [";
  for (std::size_t i = 0; i < f.choices.size(); ++i)
    e += std::string(i ? ", " : "") + "{'name': '" + f.choices[i] + "', 'type': 'str', 'value': '" +
         f.choices[i] + "', 'description': '', 'srcline': 0, 'srcfile': '', " +
         "'cconsttype': 'const char * const', 'ctype': 'std::string'}";
  return e + "], 'enum_description': '" + f.help + "'}";
}

void putStr(dr::Config& c, const std::string& name, const std::string& value) {
  dr::StrParameter p;
  p.name = name, p.value = value;
  c.strs.push_back(p);
}

/// Appends one value to a Config under the field's type.
template <class T>
void put(dr::Config& c, const std::string& name, const T& value, const FieldInfo& f) {
  if constexpr (std::is_same_v<T, bool>) {
    dr::BoolParameter p;
    p.name = name, p.value = value;
    c.bools.push_back(p);
  } else if constexpr (std::is_enum_v<T>) {
    putStr(c, name, f.choices[std::size_t(value)]);
  } else if constexpr (std::is_integral_v<T>) {
    if (fitsInt32(f)) {
      dr::IntParameter p;
      p.name = name, p.value = int(value);
      c.ints.push_back(p);
    } else {
      putStr(c, name, std::to_string(value));
    }
  } else {
    dr::DoubleParameter p;
    p.name = name, p.value = double(value);
    c.doubles.push_back(p);
  }
}

/// The bounds of a field as values of its own type (for ConfigDescription min / max).
template <class T>
void putBounds(dr::Config& lo, dr::Config& hi, const std::string& name, const FieldInfo& f) {
  if constexpr (std::is_same_v<T, bool>) {
    put(lo, name, false, f), put(hi, name, true, f);
  } else if constexpr (std::is_enum_v<T>) {
    put(lo, name, T(0), f), put(hi, name, T(f.choices.size() - 1), f);
  } else if constexpr (std::is_integral_v<T>) {
    if (fitsInt32(f))
      put(lo, name, int(f.min), f), put(hi, name, int(f.max), f);
    else  // a string of digits has no numeric bounds in the protocol
      putStr(lo, name, ""), putStr(hi, name, "");
  } else {
    put(lo, name, f.min, f), put(hi, name, f.max, f);
  }
}

dr::GroupState defaultGroupState() {
  dr::GroupState g;
  g.name = "Default", g.state = true, g.id = 0, g.parent = 0;
  return g;
}

template <class P>
const P* find(const std::vector<P>& v, const std::string& name) {
  const auto it = std::find_if(v.begin(), v.end(), [&](const P& p) { return p.name == name; });
  return it == v.end() ? nullptr : &*it;
}

/// Sets one table field from a Config when the Config holds it; every check names the parameter.
class Reader {
 public:
  Reader(const dr::Config& c, std::string ns) : c_(c), ns_(std::move(ns)) {}

  template <class T>
  void operator()(T& value, const FieldInfo& f) const {
    const std::string name = parameterName(f.name);
    const char* type = typeOf<T>(f);
    const bool asInt = std::string(type) == "int", asStr = std::string(type) == "str";
    const auto* b = find(c_.bools, name);
    const auto* i = find(c_.ints, name);
    const auto* d = find(c_.doubles, name);
    const auto* s = find(c_.strs, name);
    if (!b && !i && !d && !s) return;  // not changed
    const std::string full = ns_ + "/" + name;
    const auto wrongType = [&](const std::string& want) {
      return InvalidInput("parameter " + full + " has the wrong type: expected " + want);
    };
    if constexpr (std::is_same_v<T, bool>) {
      if (!b) throw wrongType("a bool");
      value = b->value;
    } else if constexpr (std::is_enum_v<T>) {
      if (!s) throw wrongType("a string, one of " + choicesText(f));
      const auto it = std::find(f.choices.begin(), f.choices.end(), s->value);
      if (it == f.choices.end())
        throw InvalidInput("parameter " + full + " = '" + s->value + "' is not allowed: allowed " +
                           choicesText(f));
      value = T(it - f.choices.begin());
    } else if constexpr (std::is_integral_v<T>) {
      if (asInt) {
        if (!i) throw wrongType("an int in " + range(f));
        checkRange(double(i->value), std::to_string(i->value), f, full);
        value = T(i->value);
      } else if (asStr) {
        if (!s) throw wrongType("a string of decimal digits in " + range(f));
        value = parseWhole<T>(s->value, f, full);
      }
    } else {
      double x;
      if (d)
        x = d->value;
      else if (i)  // a whole number for a floating-point option is fine
        x = i->value;
      else
        throw wrongType("a double in " + range(f));
      checkRange(x, yamlNumber(x), f, full);
      value = T(x);
    }
  }

 private:
  static std::string range(const FieldInfo& f) {
    return yamlNumber(f.min) + " .. " + yamlNumber(f.max) +
           (f.unit[0] ? std::string(" ") + f.unit : "");
  }
  static void checkRange(double v, const std::string& text, const FieldInfo& f,
                         const std::string& full) {
    if (std::isnan(v) || v < f.min || v > f.max)
      throw InvalidInput("parameter " + full + " = " + text + " is out of range: allowed " +
                         range(f) + " (" + f.help + ")");
  }
  template <class T>
  static T parseWhole(const std::string& s, const FieldInfo& f, const std::string& full) {
    const bool digits =
        !s.empty() && s.size() <= 20 &&
        std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
    if (!digits)
      throw InvalidInput("parameter " + full + " = '" + s +
                         "' is not a whole number: expected decimal digits in " + range(f));
    unsigned long long u = 0;
    try {
      u = std::stoull(s);
    } catch (const std::out_of_range&) {
      checkRange(kInf, "'" + s + "'", f, full);
    }
    if ((long double)u < (long double)f.min || (long double)u > (long double)f.max ||
        u > (unsigned long long)std::numeric_limits<T>::max())
      checkRange(kInf, "'" + s + "'", f, full);
    return T(u);
  }

  const dr::Config& c_;
  std::string ns_;
};

/// Every name in `c` must be a table field: a typo is refused, not ignored.
void checkNamesKnown(const dr::Config& c, const std::string& ns) {
  std::vector<std::string> known;
  LiveOptions().visit(
      [&](const auto&, const FieldInfo& f) { known.push_back(parameterName(f.name)); });
  const auto check = [&](const std::string& name) {
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InvalidInput(
          "parameter " + ns + "/" + name +
          " cannot be reconfigured: only the planner, refinement and vehicle options can "
          "(config/iaco3d.yaml lists them)");
  };
  for (const auto& p : c.bools) check(p.name);
  for (const auto& p : c.ints) check(p.name);
  for (const auto& p : c.doubles) check(p.name);
  for (const auto& p : c.strs)
    if (p.name != kRefusedKey) check(p.name);  // a reply sent back as it came
}

}  // namespace

dr::ConfigDescription describeOptions(const LiveOptions& dflt) {
  dr::ConfigDescription d;
  dr::Group g;
  g.name = "Default", g.type = "", g.id = 0, g.parent = 0;
  LiveOptions defaults = dflt;
  defaults.visit([&](const auto& value, const FieldInfo& f) {
    using T = std::decay_t<decltype(value)>;
    const std::string name = parameterName(f.name);
    dr::ParamDescription p;
    p.name = name;
    p.type = typeOf<T>(f);
    p.level = 0;
    p.description = std::string(f.help) + (f.unit[0] ? std::string(" [") + f.unit + "]" : "");
    if constexpr (std::is_enum_v<T>) p.edit_method = enumEditMethod(f);
    g.parameters.push_back(p);
    putBounds<T>(d.min, d.max, name, f);
    put(d.dflt, name, value, f);
  });
  d.groups.push_back(g);
  for (dr::Config* c : {&d.min, &d.max, &d.dflt}) c->groups.push_back(defaultGroupState());
  return d;
}

dr::Config toConfig(const LiveOptions& o) {
  dr::Config c;
  LiveOptions copy = o;
  copy.visit(
      [&](const auto& value, const FieldInfo& f) { put(c, parameterName(f.name), value, f); });
  c.groups.push_back(defaultGroupState());
  return c;
}

LiveOptions applyConfig(const dr::Config& c, const LiveOptions& current, const std::string& ns) {
  checkNamesKnown(c, ns);
  LiveOptions next = current;
  next.visit(Reader(c, ns));
  try {  // cross-field rules, as for the start-up parameters (parameters.cpp)
    next.planner.validate();
    RefineOptions refine = next.refine;
    refine.validate();
    VehicleOptions vehicle = next.vehicle;
    vehicle.validate();
  } catch (const InvalidInput& e) {
    throw InvalidInput("parameters in " + ns + ": " + e.what());
  }
  return next;
}

ReconfigureServer::ReconfigureServer(const ros::NodeHandle& pnh, const LiveOptions& initial,
                                     OnChange onChange, OnRefusal onRefusal)
    : pnh_(pnh),
      onChange_(std::move(onChange)),
      onRefusal_(std::move(onRefusal)),
      current_(initial) {
  pnh_.setCallbackQueue(&queue_);
  descriptionPub_ = pnh_.advertise<dr::ConfigDescription>("parameter_descriptions", 1, true);
  updatePub_ = pnh_.advertise<dr::Config>("parameter_updates", 1, true);
  descriptionPub_.publish(describeOptions(initial));
  updatePub_.publish(toConfig(initial));
  service_ = pnh_.advertiseService("set_parameters", &ReconfigureServer::onSet, this);
  spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
  spinner_->start();
}

ReconfigureServer::~ReconfigureServer() {
  if (spinner_) spinner_->stop();
}

bool ReconfigureServer::onSet(dr::Reconfigure::Request& req, dr::Reconfigure::Response& res) {
  std::lock_guard<std::mutex> lk(mutex_);
  LiveOptions next;
  try {
    next = applyConfig(req.config, current_, pnh_.getNamespace());
  } catch (const InvalidInput& e) {
    const std::string m = std::string(e.what()) + "; the old values stay";
    ROS_ERROR("%s: %s", service_.getService().c_str(), m.c_str());
    if (onRefusal_) onRefusal_(m);
    // The protocol's reply has no error field, and dynamic_reconfigure's Python client (dynparam,
    // rqt_reconfigure) turns a failed call into "service call failed", dropping its message: so
    // the reply carries the values in force (the old ones) and the reason as the string
    // `refused`, as other servers answer a value they do not take with the value they kept.
    res.config = toConfig(current_);
    dr::StrParameter why;
    why.name = kRefusedKey, why.value = m;
    res.config.strs.push_back(why);
    return true;
  }
  current_ = next;
  if (onChange_) onChange_(current_);
  res.config = toConfig(current_);
  updatePub_.publish(res.config);
  return true;
}

void ReconfigureServer::update(const LiveOptions& o) {
  std::lock_guard<std::mutex> lk(mutex_);
  current_ = o;
  updatePub_.publish(toConfig(current_));
}

}  // namespace iaco3d::ros1
