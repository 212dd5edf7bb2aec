#pragma once
// Private: lengths in the unit that fits them, so a millimetre error does not read "0.000 m".

#include <QString>

namespace pare::ui::detail {

/// "0.42 mm", "3.1 mm", "4.5 cm", "85.2 cm", "1.250 m", "2.40 km";
/// "NaN m" / "inf m" for non-finite values.
[[nodiscard]] QString lengthText(double metres);

/// The unit lengthText() uses for @p metres: its name ("mm", "cm", "m", "km") and size [m].
struct LengthUnit {
  const char* name;
  double metres;
};
[[nodiscard]] LengthUnit lengthUnit(double metres) noexcept;

}  // namespace pare::ui::detail
