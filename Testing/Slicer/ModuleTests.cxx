// The loadable module as 3D Slicer meets it (label slicer, under Xvfb, Slicer's real Qt libraries): loaded
// from its plugin file by Slicer's qSlicerLoadableModuleFactory, set up with a scene, its panel driven as a
// user does — pick a CT in the input selector (LAO then works with no other step), pick a preset, turn on
// "Show with LAO", drag a point of the emission TF, move a referenced Markups plane — each edit modifying
// the parameters node once and restarting LAO once, the light reaching K of K and Slicer's 3D view (its
// volume rendering displayable manager) drawing it; closing the scene leaves no observers.
#define QTEST_QPA_MOUSE_HANDLING // QTest mouse events through the window system: moves carry the buttons
#include "ModuleTesting.h"

#include "LAOCore/Phantom.h"
#include "LAOIO/Presets.h"
#include "LAOWidgets/LAOPanel.h"
#include "LAOWidgets/TransferFunctionEditor.h"
#include "LAOWidgets/TransferFunctionView.h"
#include "qSlicerLAOModuleWidget.h"
#include "vtkMRMLLAOParametersNode.h"
#include "vtkSlicerLAOLogic.h"

#include <qMRMLNodeComboBox.h>
#include <qMRMLThreeDView.h>
#include <qMRMLThreeDWidget.h>
#include <qSlicerAbstractCoreModule.h>
#include <qSlicerAbstractModule.h>
#include <qSlicerApplication.h>
#include <qSlicerLoadableModuleFactory.h>

#include <ctkCollapsibleButton.h>

#include <vtkMRMLCameraNode.h>
#include <vtkMRMLMarkupsPlaneNode.h>
#include <vtkMRMLScalarVolumeNode.h>
#include <vtkMRMLScene.h>
#include <vtkMRMLThreeDViewDisplayableManagerFactory.h>
#include <vtkMRMLVectorVolumeNode.h>
#include <vtkMRMLViewNode.h>
#include <vtkMRMLVolumePropertyNode.h>
#include <vtkMRMLVolumeRenderingDisplayNode.h>
#include <vtkSlicerApplicationLogic.h>
#include <vtkSlicerVolumeRenderingLogic.h>

#include <vtkAutoInit.h>
#include <vtkCallbackCommand.h>
#include <vtkControlPointsItem.h>
#include <vtkImageData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkVolumeCollection.h>

#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QIcon>
#include <QLabel>
#include <QPainter>
#include <QProgressBar>
#include <QTest>

#include <algorithm>
#include <functional>
#include <memory>

// As qSlicerVolumeRenderingModule does: registers the displayable manager's VTK object factory.
VTK_MODULE_INIT(vtkSlicerVolumeRenderingModuleMRMLDisplayableManager);

using lao::test::ModuleTest;

namespace {
// Counts a node's ModifiedEvents.
struct ModifiedCounter {
  vtkNew<vtkCallbackCommand> command;
  int count = 0;
  vtkObject* observed = nullptr;
  unsigned long tag = 0;
  explicit ModifiedCounter(vtkObject* o) : observed(o) {
    command->SetClientData(this);
    command->SetCallback(
        [](vtkObject*, unsigned long, void* self, void*) { ++static_cast<ModifiedCounter*>(self)->count; });
    tag = o->AddObserver(vtkCommand::ModifiedEvent, command);
  }
  ~ModifiedCounter() { observed->RemoveObserver(tag); }
};

// The module as Slicer's qSlicerLoadableModuleFactory makes it from the plugin file, initialised with the
// application logic, and the Volume Rendering module's logic registered as that module does (its presets
// from the Slicer tree's share folder); the Markups plane node class as the Markups module registers it.
// Made once, as Slicer makes each module once.
struct LoadedModule {
  qSlicerLoadableModuleFactory factory;
  qSlicerAbstractCoreModule* module = nullptr;
  vtkNew<vtkSlicerVolumeRenderingLogic> volumeRendering;
  QString key;
  LoadedModule() {
    qSlicerApplication* app = qSlicerApplication::application();
    factory.setVerbose(true);
    key = factory.registerFileItem(QFileInfo(LAO_MODULE_PLUGIN));
    module = factory.instantiate(key);
    if (!module) return;
    volumeRendering->SetMRMLApplicationLogic(app->applicationLogic());
    volumeRendering->SetModuleShareDirectory(LAO_VOLUME_RENDERING_SHARE_DIR);
    volumeRendering->SetMRMLScene(app->mrmlScene());
    app->mrmlScene()->RegisterNodeClass(vtkNew<vtkMRMLMarkupsPlaneNode>());
    app->applicationLogic()->SetModuleLogic("VolumeRendering", volumeRendering);
    module->initialize(app->applicationLogic());
    module->setMRMLScene(app->mrmlScene());
  }
  ~LoadedModule() {
    qSlicerApplication::application()->applicationLogic()->SetModuleLogic("VolumeRendering", nullptr);
    factory.uninstantiate(key);
  }
  vtkSlicerLAOLogic* logic() const { return vtkSlicerLAOLogic::SafeDownCast(module->logic()); }
  static LoadedModule& instance() {
    static LoadedModule* m = nullptr;
    if (!m) {
      m = new LoadedModule;
      lao::test::atApplicationExit([] { delete m; });
    }
    return *m;
  }
};

// The module panel beside a 3D view as Slicer's layout makes it (view and camera nodes named for layout
// "1"), with the Volume Rendering displayable manager registered.
struct PanelBesideView {
  QWidget window;
  QHBoxLayout* layout = new QHBoxLayout(&window);
  qMRMLThreeDWidget* threeD = new qMRMLThreeDWidget;
  QWidget* panel;
  PanelBesideView(vtkMRMLScene* scene, QWidget* panelWidget) : panel(panelWidget) {
    vtkMRMLThreeDViewDisplayableManagerFactory* factory =
        vtkMRMLThreeDViewDisplayableManagerFactory::GetInstance();
    factory->SetMRMLApplicationLogic(qSlicerApplication::application()->applicationLogic());
    if (!factory->IsDisplayableManagerRegistered("vtkMRMLVolumeRenderingDisplayableManager"))
      factory->RegisterDisplayableManager("vtkMRMLVolumeRenderingDisplayableManager");
    auto* viewNode = vtkMRMLViewNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLViewNode", "View1"));
    viewNode->SetLayoutName("1");
    auto* camera = vtkMRMLCameraNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLCameraNode", "Camera1"));
    camera->SetLayoutName("1");
    threeD->setMRMLScene(scene);
    threeD->setMRMLViewNode(viewNode);
    layout->addWidget(panel);
    layout->addWidget(threeD, 1);
    window.resize(1200, 860);
    window.show();
  }
  // The panel and the 3D view's framebuffer side by side, as one PNG.
  bool save(const char* file) const {
    const QImage p = panel->grab().toImage();
    const QImage v = threeD->threeDView()->VTKWidget()->grabFramebuffer();
    QImage both(p.width() + v.width(), std::max(p.height(), v.height()), QImage::Format_RGB888);
    both.fill(Qt::white);
    QPainter painter(&both);
    painter.drawImage(0, 0, p);
    painter.drawImage(p.width(), 0, v);
    painter.end();
    return both.save(file);
  }
};

// A mouse drag from `start` upwards by a fifth of the widget's height, in eight moves, as a user drags a
// TF point.
void dragUp(QWidget* view, const QPoint& start) {
  const QPoint end = start + QPoint(0, -view->height() / 5);
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, start);
  for (int i = 1; i <= 8; ++i) {
    QTest::mouseMove(view, start + (end - start) * i / 8);
    QTest::qWait(5);
  }
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, end);
}

// Waits (the event loop running: the panel's timer steps the logic) until the light is complete.
bool untilComplete(QProgressBar* bar, vtkSlicerLAOLogic* logic, int ms = 180000) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < ms) {
    QTest::qWait(20);
    if (logic->Step(0.0) == 1 && bar->value() == bar->maximum()) return true;
  }
  return false;
}
} // namespace

TEST_F(ModuleTest, LoadsThroughSlicersLoadableModuleFactory) {
  LoadedModule& m = LoadedModule::instance();
  ASSERT_NE(m.module, nullptr) << "the factory could not instantiate " << LAO_MODULE_PLUGIN << " (key '"
                               << m.key.toStdString() << "')";
  EXPECT_EQ(m.key, "LAO"); // the name Slicer derives from libqSlicerLAOModule.so
  EXPECT_EQ(m.module->title(), "Local Ambient Occlusion");
  EXPECT_TRUE(m.module->categories().contains("Rendering"));
  EXPECT_FALSE(m.module->contributors().isEmpty());
  EXPECT_TRUE(m.module->helpText().contains("Local Ambient Occlusion"));
  EXPECT_TRUE(m.module->acknowledgementText().contains("Hernell"));
  EXPECT_EQ(m.module->dependencies(), QStringList({"VolumeRendering", "Markups"}));
  auto* gui = qobject_cast<qSlicerAbstractModule*>(m.module);
  ASSERT_NE(gui, nullptr);
  EXPECT_FALSE(gui->icon().isNull());
  EXPECT_EQ(gui->icon().pixmap(64, 64).width(), 64) << "Resources/Icons/LAO.png from the module's resources";
  ASSERT_NE(m.logic(), nullptr);
  EXPECT_EQ(m.logic()->GetMRMLScene(), qSlicerApplication::application()->mrmlScene());
  auto* widget = dynamic_cast<qSlicerLAOModuleWidget*>(m.module->widgetRepresentation());
  ASSERT_NE(widget, nullptr);
  EXPECT_NE(widget->panel(), nullptr);
}

namespace {
using EditOnce = std::function<void(const char*, vtkObject*, const std::function<void()>&)>;

// Sections fold as in Slicer's modules: the TF and LAO open, the rest folded.
void expectSectionsFold(qSlicerLAOModuleWidget* widget) {
  const QList<ctkCollapsibleButton*> sections = widget->panel()->findChildren<ctkCollapsibleButton*>();
  ASSERT_EQ(sections.size(), 7); // main TF, emission, absorption, LAO, multiresolution, engine, rendering
  EXPECT_EQ(std::count_if(sections.begin(), sections.end(), [](auto* s) { return !s->collapsed(); }), 2);
  EXPECT_LT(widget->sizeHint().height(), 900) << "every section open: 1306 px before";
}

// Picking a CT in the input selector: LAO then works with no other step, on the default volume rendering
// nodes the Volume Rendering module makes.
void expectPickingAVolumeLightsIt(LoadedModule& m, qSlicerLAOModuleWidget* widget,
                                  vtkMRMLScalarVolumeNode* ct, QProgressBar* bar) {
  vtkSlicerLAOLogic* logic = m.logic();
  widget->findChild<qMRMLNodeComboBox*>("VolumeNodeComboBox")->setCurrentNode(ct);
  vtkMRMLLAOParametersNode* node = logic->GetActiveParametersNode();
  ASSERT_NE(node, nullptr) << "picking the volume made a parameters node";
  EXPECT_EQ(node->GetVolumeNode(), ct);
  auto* property = vtkMRMLVolumePropertyNode::SafeDownCast(node->GetVolumePropertyNode());
  ASSERT_NE(property, nullptr) << logic->GetLastError();
  vtkMRMLVolumeRenderingDisplayNode* plain = m.volumeRendering->GetFirstVolumeRenderingDisplayNode(ct);
  ASSERT_NE(plain, nullptr) << "the default volume rendering nodes";
  EXPECT_EQ(plain->GetVolumePropertyNode(), property);
  EXPECT_FALSE(plain->GetVisibility());
  EXPECT_EQ(widget->panel()->mainEditor()->scalarFunction(),
            lao::findPreset("ct-bone").volumeProperty.scalarOpacity)
      << "the editors show the main TF";
  EXPECT_EQ(bar->maximum(), 20) << "k of K of the real ray set before anything ran";
  ASSERT_TRUE(untilComplete(bar, logic)) << logic->GetLastError();
  EXPECT_EQ(bar->value(), 20);
  ASSERT_NE(logic->GetLightVolumeNode(), nullptr);
}

// Drag a point of the emission strength in its editor (open its section first, as a user does).
void dragAnEmissionPoint(qSlicerLAOModuleWidget* widget, vtkMRMLLAOParametersNode* node,
                         const EditOnce& once) {
  for (ctkCollapsibleButton* s : widget->panel()->findChildren<ctkCollapsibleButton*>())
    if (s->text().startsWith("Emission") && s->collapsed()) QTest::mouseClick(s, Qt::LeftButton);
  QTest::qWait(200);
  lao::widgets::TransferFunctionEditor* emission = widget->panel()->emissionEditor();
  auto* view = emission->view();
  vtkControlPointsItem* item = emission->scalarItem();
  ASSERT_GT(item->GetNumberOfPoints(), 1);
  once("emission drag", node, [&] { dragUp(view, view->widgetPosition(item, 1).toPoint()); });
}

// A Markups plane referenced by the node cuts the volume; adding and moving it restart LAO once each.
void addAndMoveAPlane(vtkMRMLScene* scene, vtkMRMLScalarVolumeNode* ct, vtkMRMLLAOParametersNode* node,
                      const EditOnce& once) {
  auto* plane = vtkMRMLMarkupsPlaneNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLMarkupsPlaneNode"));
  double b[6];
  ct->GetRASBounds(b);
  const double centre[3] = {0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])};
  plane->SetOriginWorld(centre);
  plane->SetNormalWorld(1, 0, 0);
  once("plane added", node, [&] { node->AddAndObserveClipPlaneNodeID(plane->GetID()); });
  once("plane moved", node, [&] { plane->SetOriginWorld(centre[0] + 5.0, centre[1], centre[2]); });
}

// Closing the scene leaves no observers on the nodes the panel and the logic watched.
void expectClosingTheSceneLeavesNoObservers(vtkMRMLScene* scene, PanelBesideView& window,
                                            qSlicerLAOModuleWidget* widget, vtkSlicerLAOLogic* logic) {
  vtkMRMLLAOParametersNode* node = logic->GetActiveParametersNode();
  vtkSmartPointer<vtkMRMLLAOParametersNode> heldNode = node;
  vtkSmartPointer<vtkMRMLNode> heldProperty = node->GetVolumePropertyNode();
  vtkSmartPointer<vtkMRMLScalarVolumeNode> heldVolume = node->GetVolumeNode();
  window.layout->removeWidget(widget);
  widget->setParent(nullptr); // the module owns its widget
  scene->Clear(0);
  QTest::qWait(50);
  EXPECT_EQ(logic->GetActiveParametersNode(), nullptr);
  EXPECT_FALSE(heldNode->HasObserver(vtkCommand::ModifiedEvent));
  EXPECT_FALSE(heldProperty->HasObserver(vtkCommand::ModifiedEvent));
  EXPECT_FALSE(heldVolume->HasObserver(vtkCommand::ModifiedEvent));
}
} // namespace

TEST_F(ModuleTest, PanelDrivenAsAUserDoes) {
  vtkMRMLScene* scene = qSlicerApplication::application()->mrmlScene();
  LoadedModule& m = LoadedModule::instance();
  ASSERT_NE(m.module, nullptr);
  vtkSlicerLAOLogic* logic = m.logic();
  auto* widget = dynamic_cast<qSlicerLAOModuleWidget*>(m.module->widgetRepresentation());
  ASSERT_NE(widget, nullptr);
  PanelBesideView window(scene, widget);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window.window));
  qMRMLThreeDWidget* threeD = window.threeD;
  ASSERT_NO_FATAL_FAILURE(expectSectionsFold(widget));

  auto* ct = lao::test::addVolumeNode(scene, lao::makeHeadPhantom(64), "CT");
  ct->CreateDefaultDisplayNodes(); // as Slicer's volume loading does
  auto* bar = widget->findChild<QProgressBar*>("ProgressBar");
  ASSERT_TRUE(bar && widget->findChild<qMRMLNodeComboBox*>("VolumeNodeComboBox"));
  ASSERT_NO_FATAL_FAILURE(expectPickingAVolumeLightsIt(m, widget, ct, bar));
  vtkMRMLLAOParametersNode* node = logic->GetActiveParametersNode();
  // The panel shows what the LOD chose and why the engine, as the logic reports them.
  EXPECT_FALSE(QString(logic->GetLODSummary()).isEmpty());
  EXPECT_EQ(widget->panel()->lodInfoLabel()->text(), QString(logic->GetLODSummary()));
  EXPECT_EQ(widget->panel()->engineInfoLabel()->text(), QString(logic->GetEngineReason()));

  // Each edit below: the parameters node (or the TF node) modified once, LAO restarted or re-lit once.
  const EditOnce once = [&](const char* what, vtkObject* edited, const std::function<void()>& edit) {
    ModifiedCounter modified(edited);
    const long restarts = logic->GetNumberOfLAORestarts(), regions = logic->GetNumberOfRegionUpdates();
    edit();
    QTest::qWait(50);
    ASSERT_TRUE(untilComplete(bar, logic)) << what << ": " << logic->GetLastError();
    EXPECT_EQ(modified.count, 1) << what;
    // A restart, or a region update for the TFs and planes (they re-light only what they reach).
    EXPECT_EQ(logic->GetNumberOfLAORestarts() - restarts + logic->GetNumberOfRegionUpdates() - regions, 1)
        << what;
  };
  auto* presets = widget->findChild<QComboBox*>("PresetComboBox");
  ASSERT_NE(presets, nullptr);
  once("preset", node, [&] {
    presets->setCurrentText("ct-vessels");
    emit presets->textActivated("ct-vessels"); // what QComboBox emits when the user picks an entry
  });
  EXPECT_EQ(node->GetNumericParameter("emissionEnabled"), 1) << "ct-vessels glows";

  auto* show = widget->findChild<QCheckBox*>("ShowInViewsCheckBox");
  ASSERT_NE(show, nullptr);
  QTest::mouseClick(show, Qt::LeftButton, Qt::NoModifier, QPoint(8, show->height() / 2));
  ASSERT_TRUE(logic->GetShowInThreeDViews());
  QTest::qWait(100);
  threeD->threeDView()->forceRender();
  EXPECT_GT(threeD->threeDView()->renderer()->GetVolumes()->GetNumberOfItems(), 0)
      << "Slicer's volume rendering displayable manager draws the LAO render volume";

  ASSERT_NO_FATAL_FAILURE(dragAnEmissionPoint(widget, node, once));
  ASSERT_NO_FATAL_FAILURE(addAndMoveAPlane(scene, ct, node, once));
  threeD->threeDView()->rotateToViewAxis("A"); // look from anterior, the whole volume in view
  threeD->threeDView()->resetCamera(true, true, true);
  threeD->threeDView()->forceRender();
  QTest::qWait(100);
  // The panel beside the 3D view, as a Slicer user sees them (docs/images/slicer-module-panel.png).
  EXPECT_TRUE(window.save("slicer-module-panel.png"));
  expectClosingTheSceneLeavesNoObservers(scene, window, widget, logic);
}
