// Controllers by name, and the gains they read from scenario files.
//
// A scenario's `controller.gains.<name>` entry is a map of gains, optionally with a
// `file:` key naming a YAML gains file, or a list of them merged in order (relative to
// the scenario), whose entries the inline ones override.  Controllers read their gains through ControllerGains, which
// reports a missing, malformed or unknown gain with the file, line and key it came from.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <typeindex>
#include <vector>

#include "runtime/common/option_table.h"
#include "runtime/control/controller.h"
#include "runtime/control/controller_types.h"
#include "runtime/model/plant_types.h"

namespace YAML {
class Node;  // yaml-cpp stays an implementation detail of the runtime library
}  // namespace YAML

namespace heli {

// What every controller may know about the run it is built for.
struct ControllerContext {
  double control_period_s = 0.01;
  double input_limit = 1.0;
  // What the controller believes the helicopter is: the scenario's design parameter set
  // (controller.design_parameters, scaled by controller.design_parameter_scale; by
  // default the plant's set).  A controller's design model, trim and feedforward come
  // from here, never from the plant (and never the time-varying true mass).
  ParameterVector design_parameters = ParameterVector::Zero();
  // Source of virtual-control time derivatives (controllers that declare they use one).
  DerivativeSource derivatives = DerivativeSource::kFilter;
};

class ControllerGains {
 public:
  ControllerGains();
  ~ControllerGains();
  ControllerGains(const ControllerGains&);
  ControllerGains& operator=(const ControllerGains&);
  // `node` may be null (no gains given), a map, or hold `file:`; `key_path` is where it
  // sits in the scenario (e.g. "controller.gains.pid").
  static ControllerGains Load(const std::string& scenario_path, const YAML::Node& node, const std::string& key_path);

  bool Has(const std::string& key) const;
  double Number(const std::string& key) const;                          // required
  double Number(const std::string& key, double fallback) const;         // optional
  std::vector<double> Numbers(const std::string& key, int size) const;  // a list of `size`
  std::string Text(const std::string& key, const std::string& fallback) const;
  // "file:line:column" and the key path of gain `key` (for range errors).
  std::string Where(const std::string& key) const;
  std::string KeyPath(const std::string& key) const;
  // Throws for every gain the controller did not read (a misspelt gain is an error).
  void RejectUnused() const;
  // Reads the gains into `settings` through the controller's gains table (its keys, units
  // and ranges, runtime/common/option_table.h): a gain the table does not declare is an
  // "unknown gain for this controller", a required one not given a "missing gain", a value
  // outside its range or a failed check an error naming the file, line and key.
  void Read(const OptionTable& table, void* settings) const;
  template <class S>
  void Read(const OptionTable& table, S* settings) const {
    RequireTableType(table, std::type_index(typeid(S)));
    Read(table, static_cast<void*>(settings));
  }
  // The gains files read, in order (resolved paths).
  const std::vector<std::string>& files() const { return files_; }
  // Every gain's key and YAML value, not where it came from: gains of the same values
  // build the same controller in the same context (a campaign checks them once).
  std::string ValuesText() const;
  // A copy with gain `key` set to `value` (a tuner's candidate), replacing any entry; its
  // messages name `source` as where the value came from.
  ControllerGains WithNumber(const std::string& key, double value, const std::string& source) const;

 private:
  struct Entry;
  const Entry& Require(const std::string& key) const;
  void ReadFields(const OptionTable& table, void* settings) const;
  void RunChecks(const OptionTable& table, const void* settings) const;
  std::string where_;     // the files, for "missing gain" messages
  std::string key_path_;  // "controller.gains.NAME"
  std::vector<std::string> files_;
  std::map<std::string, std::shared_ptr<const Entry>> entries_;
  mutable std::map<std::string, bool> used_;
};

// One free parameter of a controller's tuning (runtime/tuning/controller_tuning.h): the gains-file
// keys it sets (several: a group sharing one value, such as the x and y loops), the bounds
// of that value in the keys' unit, and whether the search moves on its logarithm (gains
// spanning decades; bounds > 0) or on the value itself.
struct TunableGain {
  std::string name;               // for reports: the first key, or the group's name
  std::vector<std::string> keys;  // gains-file keys; every one takes the value
  double lower = 0.0, upper = 0.0;
  bool log_scale = true;
};

using ControllerFactory =
    std::function<std::unique_ptr<Controller>(const ControllerGains& gains, const ControllerContext& context)>;

struct ControllerEntry {
  std::string name;
  std::string description;
  ControllerFactory make;
  bool uses_derivative_source = false;     // reads ControllerContext::derivatives
  std::vector<TunableGain> tunable_gains;  // empty: `heli tune` refuses the controller
  // Its gains by their gains-file keys (units, ranges, text): what ControllerGains::Read
  // reads, the docs' gains tables, the key checks of campaign dispersions.
  const OptionTable& (*gain_table)() = nullptr;
};

// Every controller the toolchain ships.
const std::vector<ControllerEntry>& ControllerCatalog();

// The shipped controller `name`; throws InputError for an unknown name (listing the known
// ones).
const ControllerEntry& FindController(const std::string& name);

// True if the shipped controller `name` reads ControllerContext::derivatives.
bool UsesDerivativeSource(const std::string& name);

// Builds controller `name`; throws InputError for an unknown name (listing the known
// ones) or bad gains.
std::unique_ptr<Controller> MakeController(const std::string& name, const ControllerGains& gains,
                                           const ControllerContext& context);

}  // namespace heli
