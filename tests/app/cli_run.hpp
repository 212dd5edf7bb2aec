#pragma once
// Running the pare CLI as a process from the app tests (PARE_CLI is the binary's path).

#include <QProcess>
#include <QRegularExpression>
#include <QString>
#include <QStringList>

#include <cmath>
#include <fstream>
#include <string>

namespace pare::test {

struct Run {
  int exitCode = -1;
  QString out;
  QString err;
  bool crashed = false;  ///< ended by a signal (abort, segfault), or did not finish
};

inline Run runPare(const QStringList& args,
                   const QProcessEnvironment& env = QProcessEnvironment::systemEnvironment()) {
  QProcess p;
  p.setProcessEnvironment(env);
  p.start(PARE_CLI, args);
  if (!p.waitForFinished(600000)) return {-1, {}, {}, true};
  return {p.exitCode(), QString::fromUtf8(p.readAllStandardOutput()),
          QString::fromUtf8(p.readAllStandardError()), p.exitStatus() == QProcess::CrashExit};
}

/// The number after "NAME: " at the start of a line of @p text, or NaN.
inline double field(const QString& text, const QString& name) {
  const QRegularExpression re("^" + name + ": ([-0-9.eE+]+)", QRegularExpression::MultilineOption);
  const auto m = re.match(text);
  return m.hasMatch() ? m.captured(1).toDouble() : std::nan("");
}

inline void writeBytes(const QString& path, const std::string& bytes) {
  std::ofstream(path.toStdString(), std::ios::binary) << bytes;
}

}  // namespace pare::test
