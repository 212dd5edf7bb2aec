#include <pare/widgets/view_config.hpp>

#include <cstring>
#include <iterator>

namespace pare::ui {

namespace {

constexpr const char* kViewModeNames[] = {"overlay", "side-by-side"};
constexpr const char* kColorModeNames[] = {"cloud", "height", "intensity", "own", "distance"};
static_assert(std::size(kColorModeNames) == kColorModeCount);
constexpr const char* kMatchFilterNames[] = {"all", "inliers", "outliers"};

template <typename Enum, std::size_t N>
bool fromName(const char* name, const char* const (&names)[N], Enum& out) noexcept {
  if (name == nullptr) {
    return false;
  }
  for (std::size_t i = 0; i < N; ++i) {
    if (std::strcmp(name, names[i]) == 0) {
      out = static_cast<Enum>(i);
      return true;
    }
  }
  return false;
}

}  // namespace

const char* toString(ViewMode mode) noexcept {
  return kViewModeNames[static_cast<std::size_t>(mode) % 2];
}

const char* toString(ColorMode mode) noexcept {
  return kColorModeNames[static_cast<std::size_t>(mode) % kColorModeCount];
}

const char* toString(MatchFilter filter) noexcept {
  return kMatchFilterNames[static_cast<std::size_t>(filter) % 3];
}

bool viewModeFromString(const char* name, ViewMode& mode) noexcept {
  return fromName(name, kViewModeNames, mode);
}

bool colorModeFromString(const char* name, ColorMode& mode) noexcept {
  if (name != nullptr && std::strcmp(name, "rgb") == 0) {
    mode = ColorMode::Own;
    return true;
  }
  return fromName(name, kColorModeNames, mode);
}

bool matchFilterFromString(const char* name, MatchFilter& filter) noexcept {
  return fromName(name, kMatchFilterNames, filter);
}

}  // namespace pare::ui
