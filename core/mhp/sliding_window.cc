#include "core/mhp/sliding_window.h"

#include <algorithm>

namespace sp::mhp_internal {

void WindowAggregate::Reset() {
  front_.clear();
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
  return front_.back().index;
}

void WindowAggregate::Pop() {
  if (front_.empty()) Transfer();
  front_.pop_back();
  front_ready_ = std::min(front_ready_, front_.size());
}

SphericalPolygon WindowAggregate::Dual() {
  for (; front_ready_ < front_.size(); ++front_ready_) {
    Entry& e = front_[front_ready_];
    e.dual = front_ready_ == 0 ? ray(e.index).dual : ray(e.index).dual.Intersect(front_[front_ready_ - 1].dual);
  }
  for (; back_ready_ < back_.size(); ++back_ready_) {
    back_dual_ = back_dual_.Intersect(ray(back_[back_ready_]).dual);
  }
  return front_.empty() ? back_dual_ : front_.back().dual.Intersect(back_dual_);
}

void WindowAggregate::Transfer() {
  for (auto it = back_.rbegin(); it != back_.rend(); ++it) {
    const Vec3 below = front_.empty() ? Vec3{} : front_.back().sum;
    front_.push_back({*it, ray(*it).sum + below, SphericalPolygon()});
  }
  front_ready_ = 0;
  back_.clear();
  back_ready_ = 0;
  back_sum_ = Vec3{};
  back_dual_ = SphericalPolygon();
}

}  // namespace sp::mhp_internal
