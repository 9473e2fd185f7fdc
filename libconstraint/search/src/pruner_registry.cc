#include "constraint/search/pruner_registry.h"

#include <algorithm>
#include <stdexcept>

#include "constraint/search/trapezoid_pruner.h"

namespace constraint {

void PrunerRegistry::Register(const std::string& name, Factory factory, bool available,
                              std::string unavailable_reason) {
  if (name.empty()) throw std::invalid_argument("PrunerRegistry::Register: empty name");
  if (std::any_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.name == name; })) {
    throw std::invalid_argument("PrunerRegistry::Register: \"" + name + "\" is already registered");
  }
  entries_.push_back({name, std::move(factory), available, std::move(unavailable_reason)});
}

StatusOr<std::unique_ptr<Pruner>> PrunerRegistry::Create(const std::string& name) const {
  for (const Entry& e : entries_) {
    if (e.name != name) continue;
    if (!e.available || !e.factory) {
      return Status::Error("pruner \"" + name + "\" is not available: " + e.unavailable_reason);
    }
    return e.factory();
  }
  std::string known;
  for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
  return Status::Error("unknown pruner \"" + name + "\" (known: " + known + ")");
}

bool PrunerRegistry::available(const std::string& name) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const Entry& e) { return e.name == name && e.available; });
}

std::vector<std::string> PrunerRegistry::names() const {
  std::vector<std::string> out;
  for (const Entry& e : entries_) out.push_back(e.name);
  return out;
}

void RegisterBuiltinPruners(PrunerRegistry* registry) {
  registry->Register("trapezoid", [] { return std::make_unique<TrapezoidPruner>(); });
}

}  // namespace constraint
