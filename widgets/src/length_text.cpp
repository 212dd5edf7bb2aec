#include "length_text.hpp"

#include <cmath>

namespace pare::ui::detail {

LengthUnit lengthUnit(double metres) noexcept {
  const double a = std::abs(metres);
  if (!std::isfinite(a) || a == 0.0) return {"m", 1.0};
  if (a < 0.01) return {"mm", 0.001};
  if (a < 1.0) return {"cm", 0.01};
  if (a < 1000.0) return {"m", 1.0};
  return {"km", 1000.0};
}

QString lengthText(double metres) {
  if (!std::isfinite(metres)) {
    return QStringLiteral("%1 m").arg(metres);
  }
  const double a = std::abs(metres);
  const auto in = [metres](double unit, const char* name, int decimals) {
    return QStringLiteral("%1 %2").arg(metres / unit, 0, 'f', decimals).arg(QLatin1String(name));
  };
  if (a == 0.0) return QStringLiteral("0 m");
  if (a < 0.001) return in(0.001, "mm", 2);
  if (a < 0.01) return in(0.001, "mm", 1);
  if (a < 1.0) return in(0.01, "cm", 1);
  if (a < 1000.0) return in(1.0, "m", 3);
  return in(1000.0, "km", 2);
}

}  // namespace pare::ui::detail
