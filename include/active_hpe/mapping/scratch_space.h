#pragma once
// Working memory that belongs to one object's computations but not to its value: copying the object
// (e.g. into a MapSnapshot for the planner) leaves the scratch behind instead of duplicating
// megabytes that the copy will never use. The copy starts empty and grows on first use.

namespace active_hpe::mapping {

template <typename T>
class ScratchSpace {
 public:
  ScratchSpace() = default;
  ScratchSpace(const ScratchSpace&) {}
  ScratchSpace& operator=(const ScratchSpace&) { return *this; }
  ScratchSpace(ScratchSpace&&) noexcept = default;
  ScratchSpace& operator=(ScratchSpace&&) noexcept = default;

  T& operator*() { return value_; }
  T* operator->() { return &value_; }

 private:
  T value_;
};

}  // namespace active_hpe::mapping
