#include "constraint/io/reader_registry.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "constraint/io/mechanism_file.h"
#include "constraint/io/one_line_error.h"

namespace constraint {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// The mechanism file of README "Mechanism files" (constraint-mechanism/1).
class MechanismFileReader final : public Reader {
 public:
  std::string name() const override { return "mechanism JSON"; }
  std::vector<std::string> extensions() const override { return {".json"}; }

 private:
  StatusOr<Problem> DoRead(const std::string& path, const ReadOptions&) const override {
    return ReadMechanismFile(path);
  }
};

}  // namespace

void ReaderRegistry::Add(Entry entry) {
  if (entry.name.empty()) throw std::invalid_argument("ReaderRegistry::Register: empty name");
  if (entry.extensions.empty()) {
    throw std::invalid_argument("ReaderRegistry::Register: \"" + entry.name + "\" names no extension");
  }
  for (const Entry& e : entries_) {
    if (e.name == entry.name) {
      throw std::invalid_argument("ReaderRegistry::Register: \"" + entry.name + "\" is already registered");
    }
  }
  for (std::string& ext : entry.extensions) {
    if (ext.size() < 2 || ext[0] != '.') {
      throw std::invalid_argument("ReaderRegistry::Register: \"" + entry.name + "\": extension \"" +
                                  ext + "\" must start with its dot (\".step\")");
    }
    ext = Lower(ext);
    for (const Entry& e : entries_) {
      if (std::find(e.extensions.begin(), e.extensions.end(), ext) != e.extensions.end()) {
        throw std::invalid_argument("ReaderRegistry::Register: \"" + entry.name + "\": extension \"" +
                                    ext + "\" is already taken by \"" + e.name + "\"");
      }
    }
  }
  entries_.push_back(std::move(entry));
}

void ReaderRegistry::Register(std::unique_ptr<Reader> reader) {
  if (!reader) throw std::invalid_argument("ReaderRegistry::Register: null reader");
  Entry entry{reader->name(), reader->extensions(), nullptr, ""};
  entry.reader = std::move(reader);
  Add(std::move(entry));
}

void ReaderRegistry::RegisterUnavailable(std::string name, std::vector<std::string> extensions,
                                         std::string reason) {
  Add(Entry{std::move(name), std::move(extensions), nullptr, std::move(reason)});
}

StatusOr<const Reader*> ReaderRegistry::ReaderFor(const std::string& path) const {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  if (ext.empty()) {
    return OneLineError(path + ": no file extension to tell the format by (known: " + FormatList() + ")");
  }
  for (const Entry& e : entries_) {
    if (std::find(e.extensions.begin(), e.extensions.end(), ext) == e.extensions.end()) continue;
    if (!e.reader) return OneLineError(path + ": cannot read " + e.name + " files: " + e.unavailable_reason);
    return static_cast<const Reader*>(e.reader.get());
  }
  return OneLineError(path + ": unknown file format '" + ext + "' (known: " + FormatList() + ")");
}

StatusOr<Problem> ReaderRegistry::Read(const std::string& path, const ReadOptions& options) const {
  StatusOr<const Reader*> reader = ReaderFor(path);
  if (!reader.ok()) return reader.status();
  return (*reader)->Read(path, options);
}

std::vector<std::string> ReaderRegistry::names() const {
  std::vector<std::string> out;
  for (const Entry& e : entries_) out.push_back(e.name);
  return out;
}

std::string ReaderRegistry::FormatList() const {
  std::vector<std::string> formats;
  for (const Entry& e : entries_) {
    formats.push_back(e.name + " (" + Join(e.extensions) + (e.reader ? "" : "; not available") + ")");
  }
  return formats.empty() ? "none" : Join(formats);
}

void RegisterBuiltinReaders(ReaderRegistry* registry) {
  registry->Register(std::make_unique<MechanismFileReader>());
}

}  // namespace constraint
