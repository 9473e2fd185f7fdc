#ifndef CONSTRAINT_IO_READER_REGISTRY_H_
#define CONSTRAINT_IO_READER_REGISTRY_H_

#include <memory>
#include <string>
#include <vector>

#include "constraint/io/reader.h"
#include "constraint/pipeline/problem.h"
#include "constraint/status.h"

namespace constraint {

/// The file formats a program reads, chosen by a file's extension (case-insensitive). A
/// registry is an ordinary object (no global instance): a program fills one with
/// explicit Register calls — RegisterBuiltinReaders, then each plugin's own
/// (RegisterAsmtReader, RegisterStepReader; static self-registration is dropped by
/// static linking). Owns its readers; movable, not copyable. Not thread-safe while being
/// filled; the const members may be called from any thread afterwards.
class ReaderRegistry {
 public:
  ReaderRegistry() = default;
  ReaderRegistry(ReaderRegistry&&) = default;
  ReaderRegistry& operator=(ReaderRegistry&&) = default;

  /// Adds a reader for the extensions it names.
  /// @throws std::invalid_argument on a null reader, an empty name, a name already
  /// registered, no extensions, an extension without its leading dot, or an extension
  /// another format already takes.
  void Register(std::unique_ptr<Reader> reader);
  /// Adds a format this build cannot read (a plugin built without its backend), so that
  /// a file of it is refused with `reason` ("the STEP plugin was not built: …") rather
  /// than as an unknown format. @throws std::invalid_argument as Register.
  void RegisterUnavailable(std::string name, std::vector<std::string> extensions, std::string reason);

  /// The reader for `path`'s extension, or a one-line error naming the file and the
  /// formats this registry knows (or why the format is not available).
  StatusOr<const Reader*> ReaderFor(const std::string& path) const;
  /// Reads `path` with the reader its extension selects (Reader::Read).
  StatusOr<Problem> Read(const std::string& path, const ReadOptions& options) const;

  /// Registered format names, available or not, in registration order.
  std::vector<std::string> names() const;
  /// The formats for messages and help, in registration order:
  /// "mechanism JSON (.json), FreeCAD assembly (.asmt), STEP (.step, .stp; not available)".
  std::string FormatList() const;

 private:
  struct Entry {
    std::string name;
    std::vector<std::string> extensions;  // lower case, with the dot
    std::unique_ptr<Reader> reader;       // null: not available
    std::string unavailable_reason;
  };
  void Add(Entry entry);
  std::vector<Entry> entries_;
};

/// Registers the formats of the core library: mechanism JSON (`constraint-mechanism/1`,
/// ".json"; ReadMechanismFile).
void RegisterBuiltinReaders(ReaderRegistry* registry);

}  // namespace constraint

#endif  // CONSTRAINT_IO_READER_REGISTRY_H_
