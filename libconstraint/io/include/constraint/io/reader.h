#ifndef CONSTRAINT_IO_READER_H_
#define CONSTRAINT_IO_READER_H_

#include <string>
#include <vector>

#include "constraint/pipeline/problem.h"
#include "constraint/status.h"

namespace constraint {

/// What a caller tells a reader beyond the path (the command line's input options). A
/// plain struct; each reader uses the fields that concern its format and ignores the
/// others, except `joints_path`, which a reader that takes no joints file refuses.
struct ReadOptions {
  /// Joints the format has but the library cannot model (not lower pairs: gears, rack
  /// and pinion, screws…) are left out, each with a warning, instead of refusing the
  /// file (`.asmt`; `--skip-unsupported`).
  bool skip_unsupported_joints = false;
  /// Drive the joints that the file's motions drive, at the file's start time (`.asmt`;
  /// `--free-motions` turns it off, and each motion is then a warning).
  bool apply_motions = true;
  /// A side file that holds the joints, for a format whose files hold only geometry
  /// (STEP: a `constraint-step-joints/1` file, `--joints`). Empty: none was given.
  std::string joints_path;
};

/// One file format read into a Problem: the interface of io's mechanism reader and of
/// the format plugins (plugins/asmt, plugins/step). Implementations are const and hold
/// no state between reads, so one reader may serve several threads.
///
/// Contract: Read never throws on bad input; an error is one line that names the file,
/// the item and the field ("f.asmt: part 'Part2': RotationMatrix: not a rotation").
class Reader {
 public:
  virtual ~Reader() = default;

  /// Reads `path`. Refuses `options.joints_path` if this format takes no joints file;
  /// turns an exception of DoRead into an error naming the file, and keeps every error
  /// on one line. The problem's `path` is `path` unless the reader set it.
  StatusOr<Problem> Read(const std::string& path, const ReadOptions& options) const;

  /// The format's name for people and messages ("mechanism JSON", "STEP").
  virtual std::string name() const = 0;
  /// The file extensions it reads, each with its dot, in lower case (".step", ".stp");
  /// a registry matches them case-insensitively.
  virtual std::vector<std::string> extensions() const = 0;
  /// True if the format's files hold no joints, which then come from
  /// ReadOptions::joints_path (STEP).
  virtual bool takes_joints_file() const { return false; }

 private:
  virtual StatusOr<Problem> DoRead(const std::string& path, const ReadOptions& options) const = 0;
};

}  // namespace constraint

#endif  // CONSTRAINT_IO_READER_H_
