// writeFileAtomically(): all-or-nothing writes through a temporary file beside the target.

#include <pare/error.hpp>
#include <pare/io/atomic_file.hpp>
#include <QtTest/QtTest>
#include <fstream>
#include <stdexcept>
#include <string>
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

std::string readAll(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

QStringList entries(const QTemporaryDir& dir) {
  return QDir(dir.path()).entryList(QDir::Files | QDir::Hidden | QDir::NoDotAndDotDot);
}

}  // namespace

class TestAtomicFile : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void writesAndLeavesNoTemporary() {
    QTemporaryDir dir;
    const fs::path file = fs::path(dir.path().toStdString()) / "out.txt";
    pare::io::writeFileAtomically(file, [](std::ostream& out) { out << "hello\n" << 42; });
    QCOMPARE(readAll(file), std::string("hello\n42"));
    QCOMPARE(entries(dir), QStringList{"out.txt"});
  }

  void writesThroughANamedTemporaryBesideTheTarget() {
    QTemporaryDir dir;
    const fs::path file = fs::path(dir.path().toStdString()) / "cloud.ply";
    QStringList during;
    pare::io::writeFileAtomically(file, [&](std::ostream& out) {
      out << "data";
      during = entries(dir);
    });
    QCOMPARE(during.size(), 1);
    const QString prefix = QString("cloud.ply.tmp-%1-").arg(QCoreApplication::applicationPid());
    QVERIFY2(during[0].startsWith(prefix), qPrintable(during[0]));
    QCOMPARE(entries(dir), QStringList{"cloud.ply"});
  }

  void replacesAnExistingFile() {
    QTemporaryDir dir;
    const fs::path file = fs::path(dir.path().toStdString()) / "t.txt";
    pare::io::writeFileAtomically(file, [](std::ostream& out) { out << "old"; });
    pare::io::writeFileAtomically(file, [](std::ostream& out) { out << "new"; });
    QCOMPARE(readAll(file), std::string("new"));
    QCOMPARE(entries(dir), QStringList{"t.txt"});
  }

  void throwingWriterLeavesNothing_data() {
    QTest::addColumn<bool>("existing");
    QTest::newRow("no previous file") << false;
    QTest::newRow("previous file kept") << true;
  }
  void throwingWriterLeavesNothing() {
    QFETCH(bool, existing);
    QTemporaryDir dir;
    const fs::path file = fs::path(dir.path().toStdString()) / "t.txt";
    if (existing) pare::io::writeFileAtomically(file, [](std::ostream& out) { out << "old"; });
    bool rethrown = false;
    try {
      pare::io::writeFileAtomically(file, [](std::ostream& out) {
        out << std::string(100000, 'x');
        throw std::runtime_error("writer failed");
      });
    } catch (const std::runtime_error& e) {
      rethrown = std::string(e.what()) == "writer failed";
    }
    QVERIFY(rethrown);
    QCOMPARE(fs::exists(file), existing);
    if (existing) QCOMPARE(readAll(file), std::string("old"));
    QCOMPARE(entries(dir), existing ? QStringList{"t.txt"} : QStringList{});
  }

  void failedStreamIsAnIoError() {
    QTemporaryDir dir;
    const fs::path file = fs::path(dir.path().toStdString()) / "t.txt";
    pare::io::writeFileAtomically(file, [](std::ostream& out) { out << "old"; });
    try {
      pare::io::writeFileAtomically(file, [](std::ostream& out) {
        out << "partial";
        out.setstate(std::ios::badbit);  // what a full disk looks like to the writer
      });
      QFAIL("no exception");
    } catch (const pare::IoError& e) {
      QVERIFY(e.file() == file);
      QVERIFY2(std::string(e.what()).rfind(file.string() + ": ", 0) == 0, e.what());
    }
    QCOMPARE(readAll(file), std::string("old"));
    QCOMPARE(entries(dir), QStringList{"t.txt"});
  }

  void missingFolderIsAnIoError() {
    QTemporaryDir dir;
    const fs::path file = fs::path(dir.path().toStdString()) / "no" / "such" / "t.txt";
    bool called = false;
    try {
      pare::io::writeFileAtomically(file, [&](std::ostream&) { called = true; });
      QFAIL("no exception");
    } catch (const pare::IoError& e) {
      QVERIFY2(std::string(e.what()).find("t.txt") != std::string::npos, e.what());
      QVERIFY2(std::string(e.what()).find("does not exist") != std::string::npos, e.what());
    }
    QVERIFY(!called);
    QVERIFY(!fs::exists(file.parent_path()));
  }

  void directoryTargetIsAnIoError() {
    QTemporaryDir dir;
    const fs::path target = fs::path(dir.path().toStdString()) / "sub";
    fs::create_directory(target);
    QVERIFY_THROWS_EXCEPTION(pare::IoError, pare::io::writeFileAtomically(
                                                target, [](std::ostream& out) { out << "x"; }));
    QVERIFY(fs::is_directory(target));
    QCOMPARE(entries(dir), QStringList{});
  }

  void relativePathUsesTheCurrentFolder() {
    QTemporaryDir dir;
    const fs::path before = fs::current_path();
    fs::current_path(dir.path().toStdString());
    pare::io::writeFileAtomically("rel.txt", [](std::ostream& out) { out << "r"; });
    fs::current_path(before);
    QCOMPARE(readAll(fs::path(dir.path().toStdString()) / "rel.txt"), std::string("r"));
  }
};

QTEST_APPLESS_MAIN(TestAtomicFile)
#include "tst_atomic_file.moc"
