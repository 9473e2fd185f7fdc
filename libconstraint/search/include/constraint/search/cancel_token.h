#ifndef CONSTRAINT_SEARCH_CANCEL_TOKEN_H_
#define CONSTRAINT_SEARCH_CANCEL_TOKEN_H_

#include <atomic>
#include <memory>

namespace constraint {

/// A flag that another thread raises to stop a search early (SolverOptions::cancel).
/// Copies share one flag: a caller keeps a copy and hands the options, with theirs, to
/// the search; Cancel() on any copy stops every search that holds one. The flag stays
/// raised until Clear(), so a cancel made before a search starts stops it at its first
/// box. Cancel(), cancelled() and Clear() are safe from any thread at any time (they
/// are atomic); assigning a token is not.
///
/// Copyable (a copy shares the flag); each default-constructed token has a flag of its
/// own. Not movable apart from copying, so that no token is ever left without a flag.
class CancelToken {
 public:
  CancelToken() : raised_(std::make_shared<std::atomic<bool>>(false)) {}
  CancelToken(const CancelToken&) = default;
  CancelToken& operator=(const CancelToken&) = default;

  /// Raises the flag: every search holding this token stops at its next box.
  void Cancel() const noexcept { raised_->store(true, std::memory_order_release); }
  bool cancelled() const noexcept { return raised_->load(std::memory_order_acquire); }
  /// Lowers the flag and returns whether it was raised, in one atomic step: of a cancel
  /// and a Clear that race, either the Clear sees the cancel or the flag stays raised.
  bool Clear() const noexcept { return raised_->exchange(false, std::memory_order_acq_rel); }

 private:
  std::shared_ptr<std::atomic<bool>> raised_;
};

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_CANCEL_TOKEN_H_
