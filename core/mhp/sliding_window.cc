#include "core/mhp/sliding_window.h"

#include <algorithm>

namespace sp::mhp_internal {

void WindowAggregate::Reset() {
  front_.clear();
  front_sum_.clear();
  front_ready_ = 0;
  back_.clear();
  back_ready_ = 0;
  back_sum_ = Vec3{};
  back_dual_ = SphericalPolygon();
}

void WindowAggregate::Push(int index) {
  back_.push_back(index);
  back_sum_ += ray(index).sum;
}

int WindowAggregate::Front() {
  if (front_.empty()) Transfer();
  return front_.back();
}

void WindowAggregate::Pop() {
  if (front_.empty()) Transfer();
  front_.pop_back();
  front_sum_.pop_back();
  front_ready_ = std::min(front_ready_, front_.size());
}

SphericalPolygon WindowAggregate::Dual() {
  if (front_dual_.size() < front_.size()) front_dual_.resize(front_.size());
  for (; front_ready_ < front_.size(); ++front_ready_) {
    const SphericalPolygon& d = ray(front_[front_ready_]).dual;
    front_dual_[front_ready_] = front_ready_ == 0 ? d : d.Intersect(front_dual_[front_ready_ - 1]);
  }
  for (; back_ready_ < back_.size(); ++back_ready_) {
    back_dual_ = back_dual_.Intersect(ray(back_[back_ready_]).dual);
  }
  return front_.empty() ? back_dual_ : front_dual_[front_.size() - 1].Intersect(back_dual_);
}

void WindowAggregate::Transfer() {
  Vec3 below = front_.empty() ? Vec3{} : front_sum_.back();
  for (auto it = back_.rbegin(); it != back_.rend(); ++it) {
    below = ray(*it).sum + below;
    front_.push_back(*it);
    front_sum_.push_back(below);
  }
  front_ready_ = 0;
  back_.clear();
  back_ready_ = 0;
  back_sum_ = Vec3{};
  back_dual_ = SphericalPolygon();
}

}  // namespace sp::mhp_internal
