#pragma once
// What a reader's error says, for the tests of bad files.

#include <pare/error.hpp>

#include <QtTest/QtTest>

#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace pare::test {

/// The IoError message of @p f, "NO EXCEPTION", or "WRONG EXCEPTION: ...".
inline std::string ioErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const pare::IoError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("WRONG EXCEPTION: ") + e.what();
  }
  return "NO EXCEPTION";
}

/// Writes @p content to @p file (nothing for a null content: a missing file), reads it with
/// @p read and checks the IoError starts with the file's name and contains @p keyword.
inline void verifyFileError(const std::filesystem::path& file, const QByteArray& content,
                            const QString& keyword,
                            const std::function<void(const std::filesystem::path&)>& read) {
  if (!content.isNull()) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(content.constData(), static_cast<std::streamsize>(content.size()));
  }
  const std::string error = ioErrorOf([&] { read(file); });
  QVERIFY2(error.rfind(file.string() + ": ", 0) == 0, error.c_str());
  QVERIFY2(QString::fromStdString(error).contains(keyword, Qt::CaseInsensitive), error.c_str());
}

/// A test object with a temporary folder for the files it writes.
class TempFileTest : public QObject {
protected:
  [[nodiscard]] std::filesystem::path tempPath(const QString& name) const {
    return std::filesystem::path(dir_.filePath(name).toStdString());
  }
  [[nodiscard]] bool tempDirValid() const { return dir_.isValid(); }

private:
  QTemporaryDir dir_;
};

}  // namespace pare::test
