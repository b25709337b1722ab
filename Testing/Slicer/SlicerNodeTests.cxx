// vtkMRMLLAOParametersNode inside 3D Slicer's own MRML: the basic MRML methods, scene save and reload,
// CopyContent, absent and malformed attributes, the observed TF objects and the clip plane references.
#include "SlicerTest.h"
#include "vtkMRMLLAOParametersNode.h"

#include "../Cxx/TableTesting.h"
#include "LAOCore/ParameterTable.h"
#include "LAOVTK/VTKAdapters.h"

#include <vtkMRMLCoreTestingMacros.h>
#include <vtkMRMLMarkupsPlaneNode.h>
#include <vtkMRMLScalarVolumeNode.h>
#include <vtkMRMLScene.h>

#include <vtkCallbackCommand.h>
#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>

#include <cmath>
#include <sstream>

using lao::test::SlicerTest;

namespace {
// Every LAO parameter away from its default (so a dropped attribute fails the reload test).
void setAll(vtkMRMLLAOParametersNode* n) {
  EXPECT_TRUE(n->SetParameter("radius", 12.5));
  EXPECT_TRUE(n->SetParameter("offset", 0.75));
  EXPECT_TRUE(n->SetParameter("stepFactor", 0.3));
  EXPECT_TRUE(n->SetParameter("rayFamily", "icosahedron-faces"));
  EXPECT_TRUE(n->SetParameter("subdivision", 2));
  EXPECT_TRUE(n->SetParameter("weightBias", 0.4));
  n->SetWeightDirectionRAS(0.6, 0.0, 0.8);
  EXPECT_TRUE(n->SetParameter("clipMode", "context"));
  // TFs first: switching emission or absorption on needs points (one clear error otherwise).
  n->GetEmissionColor()->AddRGBPoint(100, 1, 0.2, 0.1);
  n->GetEmissionColor()->AddRGBPoint(300.5, 0.9, 0.8, 0.1);
  n->GetEmissionStrength()->AddPoint(200, 1.5);
  EXPECT_TRUE(n->SetParameter("emissionEnabled", 1));
  EXPECT_TRUE(n->SetParameter("emissionGain", 3.0));
  n->GetAbsorptionOpacity()->AddPoint(-500, 0);
  n->GetAbsorptionOpacity()->AddPoint(400, 0.5);
  EXPECT_TRUE(n->SetParameter("absorptionEnabled", "true"));
  EXPECT_TRUE(n->SetParameter("multiresolution", "auto"));
  EXPECT_TRUE(n->SetParameter("multiresolutionBudgetMB", 64));
  EXPECT_TRUE(n->SetParameter("engine", "cpu"));
  // The other rows of the field table, each at a value inside its range other than its default.
  for (const lao::ParameterField& f : lao::parameterFields()) {
    const std::string key = f.key;
    if (f.isLAO() || key == "multiresolution" || key == "multiresolutionBudgetMB" || key == "engine")
      continue;
    const lao::Settings s = lao::test::withOtherValue(f, n->GetSettings());
    EXPECT_TRUE(n->SetParameter(f.key, lao::formatField(f, s))) << f.key;
  }
}

bool sameNode(vtkMRMLLAOParametersNode* a, vtkMRMLLAOParametersNode* b) {
  return a->GetSettings() == b->GetSettings();
}

// The text of the errors a node reports (its ErrorEvents: then they do not reach the output window).
struct ErrorCatcher {
  vtkNew<vtkCallbackCommand> command;
  std::vector<std::string> errors;
  explicit ErrorCatcher(vtkObject* o) {
    command->SetClientData(this);
    command->SetCallback([](vtkObject*, unsigned long, void* self, void* text) {
      static_cast<ErrorCatcher*>(self)->errors.push_back(static_cast<const char*>(text));
    });
    o->AddObserver(vtkCommand::ErrorEvent, command);
  }
};

struct ModifiedCounter {
  vtkNew<vtkCallbackCommand> command;
  int count = 0;
  explicit ModifiedCounter(vtkObject* o) {
    command->SetClientData(this);
    command->SetCallback(
        [](vtkObject*, unsigned long, void* self, void*) { ++static_cast<ModifiedCounter*>(self)->count; });
    o->AddObserver(vtkCommand::ModifiedEvent, command);
  }
};

int exercise() {
  vtkNew<vtkMRMLLAOParametersNode> node;
  EXERCISE_ALL_BASIC_MRML_METHODS(node.GetPointer());
  return EXIT_SUCCESS;
}
} // namespace

TEST_F(SlicerTest, NodePassesSlicersBasicMRMLMethods) {
  EXPECT_EQ(exercise(), EXIT_SUCCESS);
}

TEST_F(SlicerTest, NodeSurvivesSceneSaveAndReload) {
  vtkNew<vtkMRMLScene> scene;
  scene->RegisterNodeClass(vtkNew<vtkMRMLLAOParametersNode>().GetPointer());
  vtkMRMLScalarVolumeNode* volume =
      vtkMRMLScalarVolumeNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLScalarVolumeNode", "CT"));
  auto* node = vtkMRMLLAOParametersNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLLAOParametersNode"));
  ASSERT_NE(node, nullptr);
  setAll(node);
  node->SetAndObserveVolumeNodeID(volume->GetID());
  ASSERT_TRUE(node->GetParameters().emission.enabled);
  ASSERT_EQ(node->GetParameters().emission.color.points.size(), 2u);

  scene->SetSaveToXMLString(1);
  ASSERT_TRUE(scene->Commit());
  const std::string xml = scene->GetSceneXMLString();
  EXPECT_NE(xml.find("emissionColor"), std::string::npos) << xml;

  vtkNew<vtkMRMLScene> reloaded;
  reloaded->RegisterNodeClass(vtkNew<vtkMRMLLAOParametersNode>().GetPointer());
  reloaded->SetLoadFromXMLString(1);
  reloaded->SetSceneXMLString(xml);
  ASSERT_TRUE(reloaded->Import());
  auto* back =
      vtkMRMLLAOParametersNode::SafeDownCast(reloaded->GetFirstNodeByClass("vtkMRMLLAOParametersNode"));
  ASSERT_NE(back, nullptr);
  EXPECT_TRUE(sameNode(node, back));
  ASSERT_NE(back->GetVolumeNode(), nullptr);
  EXPECT_STREQ(back->GetVolumeNode()->GetName(), "CT");
  // The TF objects carry what was saved.
  EXPECT_TRUE(lao::vtk::fromVTK(back->GetEmissionColor()) == node->GetParameters().emission.color);
  EXPECT_TRUE(lao::vtk::fromVTK(back->GetAbsorptionOpacity()) == node->GetParameters().absorption.opacity);
}

TEST_F(SlicerTest, CopyContentCopiesEverything) {
  vtkNew<vtkMRMLLAOParametersNode> a, b;
  setAll(a);
  ASSERT_FALSE(sameNode(a, b));
  ModifiedCounter modified(b);
  b->CopyContent(a);
  EXPECT_TRUE(sameNode(a, b));
  EXPECT_EQ(modified.count, 1);
  EXPECT_TRUE(lao::vtk::fromVTK(b->GetEmissionStrength()) == a->GetParameters().emission.strength);
}

TEST_F(SlicerTest, AttributesAbsentFromAFileKeepTheirValues) {
  vtkNew<vtkMRMLLAOParametersNode> node;
  setAll(node);
  const lao::LAOParameters before = node->GetParameters();
  const char* atts[] = {"name", "LAO", "radius", "7", nullptr};
  node->ReadXMLAttributes(atts);
  lao::LAOParameters expected = before;
  expected.radius = 7;
  EXPECT_TRUE(node->GetParameters() == expected);
  EXPECT_EQ(node->GetParameter("engine"), "cpu");
  EXPECT_EQ(node->GetNumericParameter("multiresolutionBudgetMB"), 64);
}

TEST_F(SlicerTest, MalformedAttributeIsReportedAndChangesNothing) {
  vtkNew<vtkMRMLLAOParametersNode> node;
  setAll(node);
  vtkNew<vtkMRMLLAOParametersNode> reference;
  reference->CopyContent(node);
  ModifiedCounter modified(node);
  for (const char* bad : {"radius", "engine", "multiresolutionBudgetMB", "emissionColor", "clipMode"}) {
    const char* atts[] = {"radius", "9", bad, "1 2 x", nullptr};
    const int before = logged();
    node->ReadXMLAttributes(atts);
    expectVTKMessages(1);
    EXPECT_EQ(logged() - before, 1) << bad;
    EXPECT_TRUE(sameNode(node, reference)) << bad;
  }
  EXPECT_EQ(modified.count, 0);
}

TEST_F(SlicerTest, EditingATFObjectFiresOneModified) {
  vtkNew<vtkMRMLLAOParametersNode> node;
  ModifiedCounter modified(node);
  node->GetEmissionColor()->AddRGBPoint(150, 1, 0.5, 0);
  EXPECT_EQ(modified.count, 1);
  ASSERT_EQ(node->GetParameters().emission.color.points.size(), 1u);
  EXPECT_EQ(node->GetParameters().emission.color.points[0].x, 150);

  // A batch: three edits, one Modified.
  const int wasModifying = node->StartModify();
  node->GetEmissionStrength()->AddPoint(100, 0);
  node->GetEmissionStrength()->AddPoint(300, 2);
  node->GetAbsorptionOpacity()->AddPoint(0, 0.2);
  node->EndModify(wasModifying);
  EXPECT_EQ(modified.count, 2);
  EXPECT_EQ(node->GetParameters().emission.strength.points.size(), 2u);
  EXPECT_EQ(node->GetParameters().absorption.opacity.points.size(), 1u);

  // An invalid edit (opacity above 1) is reported and undone in the object as well.
  node->GetAbsorptionOpacity()->AddPoint(50, 3.0);
  expectVTKMessages(1);
  EXPECT_EQ(modified.count, 2);
  EXPECT_EQ(node->GetAbsorptionOpacity()->GetSize(), 1);
}

TEST_F(SlicerTest, SettersValidateAndFireOnce) {
  vtkNew<vtkMRMLLAOParametersNode> node;
  ModifiedCounter modified(node);
  EXPECT_TRUE(node->SetParameter("radius", 14));
  EXPECT_EQ(node->GetNumericParameter("radius"), 14);
  EXPECT_EQ(node->GetParameter("radius"), "14");
  EXPECT_EQ(modified.count, 1);
  EXPECT_TRUE(node->SetParameter("radius", "14")); // unchanged: no event
  EXPECT_EQ(modified.count, 1);
  EXPECT_FALSE(node->SetParameter("offset", 20)); // offset must stay below the radius
  EXPECT_FALSE(node->SetParameter("rayFamily", "cube"));
  EXPECT_FALSE(node->SetParameter("engine", "quantum"));
  EXPECT_FALSE(node->SetParameter("engine", 7)); // an enum row's index out of range
  EXPECT_FALSE(node->SetParameter("no-such-setting", 1));
  expectVTKMessages(5);
  EXPECT_EQ(node->GetNumericParameter("offset"), 0.5);
  EXPECT_EQ(node->GetParameter("rayFamily"), "icosahedron-faces");
  EXPECT_EQ(node->GetParameter("engine"), "auto");
  EXPECT_TRUE(std::isnan(node->GetNumericParameter("emissionColor"))); // a TF is not one number
  EXPECT_TRUE(std::isnan(node->GetNumericParameter("no-such-setting")));
  EXPECT_EQ(modified.count, 1);
  EXPECT_EQ(node->GetNumberOfRays(), 20);
  EXPECT_TRUE(node->SetParameter("subdivision", 2));
  EXPECT_EQ(node->GetNumberOfRays(), 320);
  double ras[3];
  node->SetWeightDirectionRAS(0, 0.6, 0.8);
  node->GetWeightDirectionRAS(ras);
  EXPECT_EQ(ras[1], 0.6);
  EXPECT_EQ(node->GetParameters().weightDirection.y, -0.6); // LPS inside
}

TEST_F(SlicerTest, ClipPlanesFollowTheReferencedPlaneNodes) {
  vtkNew<vtkMRMLScene> scene;
  scene->RegisterNodeClass(vtkNew<vtkMRMLLAOParametersNode>().GetPointer());
  scene->RegisterNodeClass(vtkNew<vtkMRMLMarkupsPlaneNode>().GetPointer());
  auto* node = vtkMRMLLAOParametersNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLLAOParametersNode"));
  auto* plane = vtkMRMLMarkupsPlaneNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLMarkupsPlaneNode"));
  ASSERT_TRUE(node && plane);
  plane->SetOriginWorld(10, 20, 30);
  plane->SetNormalWorld(1, 0, 0);
  node->AddAndObserveClipPlaneNodeID(plane->GetID());
  ASSERT_EQ(node->GetNumberOfClipPlanes(), 1);
  const lao::ClipPlane& c = node->GetParameters().clipPlanes[0];
  EXPECT_NEAR(c.origin.x, -10, 1e-9); // LPS
  EXPECT_NEAR(c.origin.y, -20, 1e-9);
  EXPECT_NEAR(c.origin.z, 30, 1e-9);
  EXPECT_NEAR(c.normal.x, -1, 1e-9);

  ModifiedCounter modified(node);
  plane->SetOriginWorld(12, 20, 30); // the clinician moves the plane
  EXPECT_GE(modified.count, 1);
  EXPECT_NEAR(node->GetParameters().clipPlanes[0].origin.x, -12, 1e-9);

  node->RemoveClipPlaneNodeID(plane->GetID());
  EXPECT_EQ(node->GetNumberOfClipPlaneNodes(), 0);
}

// Every row of the field table through the node's scripting API, the way Python in Slicer sets it: the ends
// of its range are taken, a value just outside is refused with one error naming the setting and the range
// (and changes nothing), and a new node reads the table's default.
TEST_F(SlicerTest, EveryTableRowIsAParameterWithTheTablesRange) {
  vtkNew<vtkMRMLLAOParametersNode> fresh;
  for (const lao::ParameterField& f : lao::parameterFields())
    EXPECT_EQ(fresh->GetParameter(f.key), lao::formatField(f, lao::Settings())) << f.key;
  EXPECT_EQ(fresh->GetParameterNames().size(), lao::parameterFields().size());

  for (const lao::ParameterField& f : lao::parameterFields()) {
    vtkNew<vtkMRMLLAOParametersNode> node;
    node->SetParameter("multiresolution", "auto"); // light LOD's rule
    node->SetParameter("offset", 0.0);             // below any radius
    ErrorCatcher caught(node);
    const lao::Settings before = node->GetSettings();
    auto refuse = [&](const std::string& text, const std::string& expected) {
      const std::size_t n = caught.errors.size();
      EXPECT_FALSE(node->SetParameter(f.key, text)) << f.key << " = " << text;
      ASSERT_EQ(caught.errors.size(), n + 1) << f.key << " = " << text;
      EXPECT_NE(caught.errors.back().find(f.key), std::string::npos) << caught.errors.back();
      EXPECT_NE(caught.errors.back().find(expected), std::string::npos) << caught.errors.back();
      EXPECT_TRUE(node->GetSettings() == before) << f.key;
    };
    auto take = [&](double v) {
      lao::Settings s = before;
      lao::setNumericValue(f, s, v);
      const std::string text = lao::formatField(f, s);
      EXPECT_TRUE(node->SetParameter(f.key, text)) << f.key << " = " << text;
      EXPECT_EQ(node->GetParameter(f.key), text);
      node->SetSettings(before);
    };
    if (f.kind() == lao::FieldKind::Double || f.kind() == lao::FieldKind::Int) {
      const lao::Range r = lao::fieldRange(f, before);
      if (std::isfinite(r.lo) && !r.loOpen) take(r.lo);
      if (std::isfinite(r.hi) && !r.hiOpen) take(r.hi);
      if (f.special.name) take(f.special.value);
      for (bool upper : {false, true})
        if (const auto v = lao::test::justOutside(f, before, upper)) refuse(lao::formatDouble(*v), r.text());
    } else if (f.kind() == lao::FieldKind::Enum) {
      for (int i = 0; i < std::get<lao::EnumRef>(f.slot).count; ++i)
        if (!(std::string(f.key) == "engine" && i == static_cast<int>(lao::Engine::GL) &&
              before.lightLOD >= 0))
          take(i);
      refuse("no-such-name", lao::enumChoices(f));
    } else if (f.kind() == lao::FieldKind::Bool) {
      if (!f.rule) take(0), take(1);
      refuse("maybe", f.key);
    }
  }
  EXPECT_EQ(fresh->GetParameter("no-such-setting"), "");
  EXPECT_FALSE(fresh->SetParameter("no-such-setting", "1"));
  expectVTKMessages(1);
}

// A row added to the field table is an attribute of the node's XML and a parameter for Python, with no
// change to the node.
TEST_F(SlicerTest, ARowAddedToTheTableIsSavedWithTheScene) {
  lao::ParameterField row = lao::parameterField("exposure"); // shares the exposure's member of Settings
  row.key = "testOnlySetting";
  row.json = "render.testOnly";
  row.cli = "--test-only";
  row.help = "a setting only this test declares";
  row.slot = +[](lao::Settings& s) -> double& { return s.exposure; };
  lao::addParameterField(row);
  vtkNew<vtkMRMLLAOParametersNode> node;
  EXPECT_TRUE(node->SetParameter("testOnlySetting", "3.5"));
  std::stringstream xml;
  node->WriteXML(xml, 0);
  EXPECT_NE(xml.str().find(" testOnlySetting=\"3.5\""), std::string::npos) << xml.str();
  vtkNew<vtkMRMLLAOParametersNode> read;
  const char* atts[] = {"testOnlySetting", "4.25", nullptr};
  read->ReadXMLAttributes(atts);
  EXPECT_EQ(read->GetParameter("testOnlySetting"), "4.25");
  EXPECT_FALSE(node->SetParameter("testOnlySetting", "0")); // (0, 100]: one error
  expectVTKMessages(1);
  lao::removeParameterField("testOnlySetting");
}
