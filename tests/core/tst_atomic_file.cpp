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

  void batchIsAllOrNothing() {
    // A failing second file: the first, already staged, must not appear either.
    QTemporaryDir dir;
    const fs::path root(dir.path().toStdString());
    pare::io::writeFileAtomically(root / "a.txt", [](std::ostream& out) { out << "old"; });
    bool threw = false;
    {
      pare::io::AtomicWriteBatch batch;
      batch.add(root / "a.txt", [](std::ostream& out) { out << "new"; });
      try {
        batch.add(root / "missing" / "b.txt", [](std::ostream& out) { out << "b"; });
      } catch (const pare::IoError& e) {
        threw = std::string(e.what()).find("does not exist") != std::string::npos;
      }
    }
    QVERIFY(threw);
    QCOMPARE(readAll(root / "a.txt"), std::string("old"));
    QCOMPARE(entries(dir), QStringList{"a.txt"});
    // Committed: both appear.
    pare::io::AtomicWriteBatch batch;
    batch.add(root / "a.txt", [](std::ostream& out) { out << "new"; });
    batch.add(root / "b.txt", [](std::ostream& out) { out << "b"; });
    QCOMPARE(readAll(root / "a.txt"), std::string("old"));
    batch.commit();
    QCOMPARE(readAll(root / "a.txt"), std::string("new"));
    QCOMPARE(readAll(root / "b.txt"), std::string("b"));
    QCOMPARE(entries(dir), (QStringList{"a.txt", "b.txt"}));
  }

  void symbolicLinkIsFollowed() {
    QTemporaryDir dir;
    const fs::path root(dir.path().toStdString());
    fs::create_symlink("real.txt", root / "link.txt");  // dangling until written
    pare::io::writeFileAtomically(root / "link.txt", [](std::ostream& out) { out << "through"; });
    QVERIFY(fs::is_symlink(fs::symlink_status(root / "link.txt")));
    QCOMPARE(readAll(root / "real.txt"), std::string("through"));
  }

  void deviceIsWrittenInPlaceNotReplaced() {
    // /dev/null must stay a character device (as root a rename would replace it); /dev/full
    // reports the failed write.
    if (!fs::exists("/dev/null") || !fs::exists("/dev/full"))
      QSKIP("no /dev/null or /dev/full here");
    pare::io::writeFileAtomically("/dev/null",
                                  [](std::ostream& out) { out << std::string(100000, 'x'); });
    QVERIFY(fs::is_character_file("/dev/null"));
    bool threw = false;
    try {
      pare::io::writeFileAtomically("/dev/full",
                                    [](std::ostream& out) { out << std::string(100000, 'x'); });
    } catch (const pare::IoError& e) {
      threw = std::string(e.what()).find("/dev/full") != std::string::npos;
    }
    QVERIFY(threw);
    QVERIFY(fs::is_character_file("/dev/full"));
  }
};

QTEST_APPLESS_MAIN(TestAtomicFile)
#include "tst_atomic_file.moc"
