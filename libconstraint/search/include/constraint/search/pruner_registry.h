#ifndef CONSTRAINT_SEARCH_PRUNER_REGISTRY_H_
#define CONSTRAINT_SEARCH_PRUNER_REGISTRY_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "constraint/search/pruner.h"
#include "constraint/status.h"

namespace constraint {

/// Named pruner factories. A registry is an ordinary object (no global instance):
/// a program fills one with explicit Register calls — RegisterBuiltinPruners, then
/// each plugin's own (static self-registration is dropped by static linking).
/// Not thread-safe while being filled; Create is const and may be called from any
/// thread afterwards.
class PrunerRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Pruner>()>;

  /// Adds a pruner. A plugin built without its backend registers itself as not
  /// available, with the reason, so that asking for it explains what is missing.
  /// @throws std::invalid_argument on a duplicate or empty name.
  void Register(const std::string& name, Factory factory, bool available = true,
                std::string unavailable_reason = "");

  /// A new pruner, or an error naming the pruner and why it cannot be made.
  StatusOr<std::unique_ptr<Pruner>> Create(const std::string& name) const;
  bool available(const std::string& name) const;
  /// Registered names, available or not, in registration order.
  std::vector<std::string> names() const;

 private:
  struct Entry {
    std::string name;
    Factory factory;
    bool available;
    std::string unavailable_reason;
  };
  std::vector<Entry> entries_;
};

/// Registers the pruners of the core library: "trapezoid".
void RegisterBuiltinPruners(PrunerRegistry* registry);

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_PRUNER_REGISTRY_H_
