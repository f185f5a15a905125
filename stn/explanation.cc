// Explanations: negative cycles turned into words a caller can show to an operator.

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "stn/network_impl.h"

namespace sextant::stn {

using internal::IsNowRef;
using internal::NowRefNode;

const std::string& Network::Impl::DisplayName(TimepointId t, std::string* buf) const {
  if (!names_[t].empty()) return names_[t];
  *buf = absl::StrCat("t", t);
  return *buf;
}

std::string Network::Impl::ConstraintText(TimepointId from, TimepointId to, Time min,
                                          Time max) const {
  std::string a, b;
  const std::string from_name = ValidTimepoint(from) ? DisplayName(from, &a) : std::string("?");
  const std::string to_name = ValidTimepoint(to) ? DisplayName(to, &b) : std::string("?");
  return Format().RangeText(to_name, from_name, to == kOrigin, from == kOrigin, min, max);
}

std::string Network::Impl::DescribeSide(EdgeRef r, ConstraintId candidate) const {
  std::string a, b;
  if (IsNowRef(r)) {
    return absl::StrCat("now (", DisplayName(NowRefNode(r), &a), " >= ", Format().TimeText(now_),
                        ")");
  }
  const Edge& edge = edges_[r];
  if (edge.cid == kExecution) {
    const TimepointId t = edge.side == Side::kMax ? edge.to : edge.from;
    const Time at = edge.side == Side::kMax ? edge.weight : -edge.weight;
    return absl::StrCat("the execution of ", DisplayName(t, &a), " at ", Format().TimeText(at));
  }
  const Constraint& c = constraints_[edge.cid].c;
  const std::string who =
      edge.cid == candidate
          ? (c.label.empty() ? std::string("the new constraint")
                             : absl::StrCat("the new constraint '", c.label, "'"))
          : (c.label.empty() ? absl::StrCat("constraint ", edge.cid)
                             : absl::StrCat("'", c.label, "'"));
  const std::string& from_name = DisplayName(c.from, &a);
  const std::string& to_name = DisplayName(c.to, &b);
  const bool is_max = edge.side == Side::kMax;
  return absl::StrCat(who, " (",
                      Format().BoundText(to_name, from_name, c.to == kOrigin, c.from == kOrigin,
                                         is_max, is_max ? c.max : c.min),
                      ")");
}

void Network::Impl::FillConflict(const std::vector<EdgeRef>& cycle, ConstraintId candidate,
                                 const std::string& what, Conflict* conflict) const {
  conflict->cycle.clear();
  conflict->edges.clear();
  std::vector<std::string> parts;
  Wide total = 0;
  for (const EdgeRef r : cycle) {
    ConstraintSide side = SideOf(r);
    if (side.id == candidate && candidate >= 0) side.id = kCandidate;
    conflict->cycle.push_back(side);
    conflict->edges.push_back({From(r), To(r), internal::ToTime(Weight(r))});
    total += Weight(r);
    parts.push_back(DescribeSide(r, candidate));
  }
  conflict->message =
      absl::StrCat(what, " conflicts with the network: these cannot all hold (their cycle sums to ",
                   Format().DurationText(internal::ToTime(total)), "): ",
                   absl::StrJoin(parts, "; "));
}

}  // namespace sextant::stn
