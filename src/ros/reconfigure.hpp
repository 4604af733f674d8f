// iaco3d ROS front end — dynamic_reconfigure for the planner and refinement options, served from
// the Options tables (no .cfg file).
//
// Debian 12 has dynamic_reconfigure's messages, its Python client (dynparam, rqt_reconfigure)
// and config_init_mutex, but not its C++ server generator; and the project keeps ONE options
// table per algorithm. So, as ddynamic_reconfigure does, the node serves the protocol directly:
//   ~set_parameters          dynamic_reconfigure/Reconfigure (the changed values in, every value
//   out) ~parameter_descriptions  dynamic_reconfigure/ConfigDescription (latched; one group
//   "Default") ~parameter_updates       dynamic_reconfigure/Config (latched; republished on every
//   change)
// and builds all three from PlannerOptions::visit, RefineOptions::visit and VehicleOptions::visit
// (FieldInfo: name, unit, range, help, enum choices). Types: bool -> bool, enum -> str (with an
// enum edit_method), an integer whose range fits 32 bits -> int, the 64-bit seed -> str of decimal
// digits, floating point -> double.
#pragma once

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "options_table.hpp"

namespace iaco3d::ros1 {

/// The options dynamic_reconfigure may change while the node runs: every field of the planner
/// table (algorithm, search graph, colony with time_limit, IACO, ACO), of the refinement table
/// and of the vehicle table (speed, objective, departure: planners/travel_cost.hpp). The node
/// options and the map options are not here: they shape the lattice, which ~load_map rebuilds.
struct LiveOptions {
  PlannerOptions planner;
  RefineOptions refine;
  VehicleOptions vehicle;

  template <class V>
  void visit(V&& v) {
    planner.visit(v);
    refine.visit(v);
    vehicle.visit(v);
  }
};

/// The string in a ~set_parameters reply that names why a change was refused (absent when the
/// change was applied); a Config sent back with it is accepted.
inline constexpr const char* kRefusedKey = "refused";

/// The ConfigDescription of the tables; `dflt` gives the defaults shown (the start-up values).
dynamic_reconfigure::ConfigDescription describeOptions(const LiveOptions& dflt);

/// Every value of `o` as a dynamic_reconfigure Config (with the group state of "Default").
dynamic_reconfigure::Config toConfig(const LiveOptions& o);

/// `current` with the values of `c` applied (names not in `c` keep their value), checked field by
/// field against the tables and then as a whole (PlannerOptions/RefineOptions::validate).
/// @param ns the node's private namespace, to name each parameter in full.
/// @throw InvalidInput naming the parameter, its value and what is allowed, for the first bad
///        one (an unknown name, a wrong type, a value out of range, a cross-field rule).
LiveOptions applyConfig(const dynamic_reconfigure::Config& c, const LiveOptions& current,
                        const std::string& ns);

/// The dynamic_reconfigure server of the node (see the top of this file), with its own callback
/// queue and thread.
class ReconfigureServer {
 public:
  /// Called with the new options after a change was accepted.
  using OnChange = std::function<void(const LiveOptions&)>;
  /// Called with the message of a refused change (the options stay as they were).
  using OnRefusal = std::function<void(const std::string&)>;

  ReconfigureServer(const ros::NodeHandle& pnh, const LiveOptions& initial, OnChange onChange,
                    OnRefusal onRefusal);
  ~ReconfigureServer();
  /// The options changed by the node itself (~depart on ~load_currents): held and published on
  /// ~parameter_updates, so the next change starts from them.
  void update(const LiveOptions& o);

 private:
  /// Applies req.config; a refused change keeps the old values and answers them with the reason
  /// as the string kRefusedKey (onRefusal_ hears it too).
  bool onSet(dynamic_reconfigure::Reconfigure::Request& req,
             dynamic_reconfigure::Reconfigure::Response& res);

  ros::NodeHandle pnh_;
  ros::CallbackQueue queue_;
  OnChange onChange_;
  OnRefusal onRefusal_;
  std::mutex mutex_;  // guards current_
  LiveOptions current_;
  ros::Publisher descriptionPub_, updatePub_;
  ros::ServiceServer service_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};

}  // namespace iaco3d::ros1
