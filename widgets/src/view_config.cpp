#include <pare/widgets/view_config.hpp>

#include <cstring>

namespace pare::ui {

namespace {

constexpr const char* kViewModeNames[] = {"overlay", "side-by-side"};
constexpr const char* kColorModeNames[] = {"cloud", "height", "intensity", "own"};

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
  return kColorModeNames[static_cast<std::size_t>(mode) % 4];
}

bool viewModeFromString(const char* name, ViewMode& mode) noexcept {
  return fromName(name, kViewModeNames, mode);
}

bool colorModeFromString(const char* name, ColorMode& mode) noexcept {
  return fromName(name, kColorModeNames, mode);
}

}  // namespace pare::ui
