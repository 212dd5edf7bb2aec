// File > Open recent and drag and drop: the list in QSettings (order, de-duplication, limit,
// vanished files), what loading records, what a drop of one, two or three files opens, and a
// real QDropEvent on the window.

#include <pare/io/cloud_io.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/recent_files.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QAction>
#include <QApplication>
#include <QDropEvent>
#include <QFile>
#include <QMenu>
#include <QMimeData>
#include <QSettings>
#include <QTemporaryDir>
#include <QUrl>

#include <memory>

#include "test_support.hpp"
#include "workbench_fixture.hpp"

using pare::test::samplePath;

using pare::ui::FileRole;
using pare::ui::RecentFiles;

namespace {}  // namespace

class TestRecentFiles : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void initTestCase() {
    QVERIFY(settingsDir_.isValid());
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settingsDir_.path());
    QSettings::setDefaultFormat(QSettings::NativeFormat);
  }
  void init() { RecentFiles::clear(); }

  void newestFirstOncePerRole() {
    QTemporaryDir dir;
    const QString a = touch(dir, "a.ply");
    const QString b = touch(dir, "b.ply");
    RecentFiles::add(FileRole::Source, a);
    RecentFiles::add(FileRole::Target, b);
    RecentFiles::add(FileRole::Source, a);  // moves to the front, not twice
    RecentFiles::add(FileRole::Target, a);  // another role: another entry
    const auto list = RecentFiles::list();
    QCOMPARE(list.size(), std::size_t{3});
    QCOMPARE(list[0].role, FileRole::Target);
    QCOMPARE(list[0].path, a);
    QCOMPARE(list[1].role, FileRole::Source);
    QCOMPARE(list[2].path, b);
  }

  void limitedAndVanishedFilesDropped() {
    QTemporaryDir dir;
    for (int i = 0; i < RecentFiles::kMaxEntries + 5; ++i) {
      RecentFiles::add(FileRole::Source, touch(dir, qPrintable(QStringLiteral("c%1.ply").arg(i))));
    }
    auto list = RecentFiles::list();
    QCOMPARE(list.size(), std::size_t{RecentFiles::kMaxEntries});
    QVERIFY(list.front().path.endsWith(QStringLiteral("c16.ply")));
    QVERIFY(QFile::remove(list.front().path));
    list = RecentFiles::list();
    QCOMPARE(list.size(), std::size_t{RecentFiles::kMaxEntries - 1});
    QVERIFY(list.front().path.endsWith(QStringLiteral("c15.ply")));
  }

  void loadingRecordsAndTheMenuReopens() {
    pare::ui::MainWindow window;
    window.setErrorDialogsEnabled(false);
    window.loadSource(samplePath("src.npy"));
    window.loadTarget(samplePath("ref.npy"));
    QVERIFY(!window.openSource(samplePath("missing.npy")));  // failures are not recorded
    const auto list = RecentFiles::list();
    QCOMPARE(list.size(), std::size_t{2});
    QCOMPARE(list[0].role, FileRole::Target);
    QCOMPARE(list[1].role, FileRole::Source);
    // A fresh window reopens the source from File > Open recent.
    pare::ui::MainWindow other;
    other.setErrorDialogsEnabled(false);
    auto* menu = other.findChild<QMenu*>(QStringLiteral("menuRecent"));
    QVERIFY(menu != nullptr);
    Q_EMIT menu->aboutToShow();
    QAction* reopen = nullptr;
    for (QAction* action : menu->actions()) {
      if (action->text().startsWith(QStringLiteral("[source] src.npy"))) reopen = action;
    }
    QVERIFY(reopen != nullptr);
    reopen->trigger();
    QVERIFY(other.session().source() != nullptr);
    QCOMPARE(other.session().source()->size(), std::size_t{15953});
    QVERIFY(other.session().target() == nullptr);
  }

  void droppingFiles() {
    pare::ui::MainWindow window;
    window.setErrorDialogsEnabled(false);
    // Two files: source and target; three: and the ground truth.
    QVERIFY(window.openDroppedFiles({samplePath("src.npy"), samplePath("ref.npy")}));
    QCOMPARE(window.session().source()->size(), std::size_t{15953});
    QCOMPARE(window.session().target()->size(), std::size_t{18977});
    QVERIFY(!window.session().groundTruth());
    QVERIFY(window.openDroppedFiles(
        {samplePath("ref.npy"), samplePath("src.npy"), samplePath("gt.npy")}));
    QCOMPARE(window.session().source()->size(), std::size_t{18977});
    QVERIFY(window.session().groundTruth().has_value());
    // One cloud with both slots taken is ambiguous: nothing changes, the status bar asks.
    QVERIFY(!window.openDroppedFiles({samplePath("src.npy")}));
    QCOMPARE(window.session().source()->size(), std::size_t{18977});
    QVERIFY(window.resultStatusText().contains(QStringLiteral("source or target")));
    QVERIFY(!window.openDroppedFiles({}));
    // A bad file in a drop stops there with its name in the status bar.
    pare::ui::MainWindow fresh;
    fresh.setErrorDialogsEnabled(false);
    QVERIFY(!fresh.openDroppedFiles({samplePath("src.npy"), samplePath("nope.ply")}));
    QVERIFY(fresh.resultStatusText().contains(QStringLiteral("nope.ply")));
    // One cloud into an empty window: the source.
    pare::ui::MainWindow single;
    single.setErrorDialogsEnabled(false);
    QVERIFY(single.openDroppedFiles({samplePath("ref.npy")}));
    QCOMPARE(single.session().source()->size(), std::size_t{18977});
  }

  void aRealDropEventOpensThePair() {
    pare::ui::MainWindow window;
    window.setErrorDialogsEnabled(false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QMimeData mime;
    mime.setUrls(
        {QUrl::fromLocalFile(samplePath("src.npy")), QUrl::fromLocalFile(samplePath("ref.npy"))});
    const QPointF at(window.width() / 2.0, window.height() / 2.0);
    QDragEnterEvent enter(at.toPoint(), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&window, &enter);
    QVERIFY(enter.isAccepted());
    QDropEvent drop(at, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&window, &drop);
    QVERIFY(window.session().source() != nullptr && window.session().target() != nullptr);
    QCOMPARE(window.session().target()->size(), std::size_t{18977});
    // Non-local URLs are refused at drag-enter.
    QMimeData remote;
    remote.setUrls({QUrl(QStringLiteral("https://example.org/a.ply"))});
    QDragEnterEvent refuse(at.toPoint(), Qt::CopyAction, &remote, Qt::LeftButton, Qt::NoModifier);
    refuse.setAccepted(false);
    QApplication::sendEvent(&window, &refuse);
    QVERIFY(!refuse.isAccepted());
  }

private:
  static QString touch(const QTemporaryDir& dir, const char* name) {
    const QString path = dir.filePath(QLatin1String(name));
    QFile file(path);
    if (!file.open(QIODevice::WriteOnly)) qFatal("cannot create %s", qPrintable(path));
    return path;
  }

  QTemporaryDir settingsDir_;
};

int main(int argc, char** argv) {
  pare::ui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("pare-workbench-tests"));
  TestRecentFiles test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_recent_files.moc"
