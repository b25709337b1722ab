// Loads the LAO plugin the way ParaView does (its plugin loader, into the server manager of a builtin
// session; no Python, no display) and checks that LAO Light's settings survive a saved state: what a user
// sets and saves in ParaView must come back, on the proxy and on the filter it drives.
//   LAOParaViewPluginState PLUGIN STATE.pvsm
// Prints one line per check; exit 0 when all pass.
#include <vtkClientServerStream.h>
#include <vtkDataObject.h>
#include <vtkInitializationHelper.h>
#include <vtkNew.h>
#include <vtkPVArrayInformation.h>
#include <vtkPVDataInformation.h>
#include <vtkProcessModule.h>
#include <vtkSMParaViewPipelineController.h>
#include <vtkSMPluginManager.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxyManager.h>
#include <vtkSMSession.h>
#include <vtkSMSessionProxyManager.h>
#include <vtkSMSourceProxy.h>
#include <vtkSmartPointer.h>

#include <cstdio>
#include <string>

namespace {
int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAIL", what.c_str());
  std::fflush(stdout);
  failures += !ok;
}

// A getter of the filter the proxy drives (its client-side object: a builtin session has no other), called
// through ParaView's client-server interpreter, so through the plugin's own wrapping and not a second copy of
// the class linked in here.
vtkClientServerStream filterReply(vtkSMProxy* light, const char* method, const char* key = nullptr) {
  vtkClientServerStream s;
  s << vtkClientServerStream::Invoke << light->GetClientSideObject() << method;
  if (key) s << key;
  s << vtkClientServerStream::End;
  light->GetSession()->ExecuteStream(light->GetLocation(), s, true);
  return light->GetSession()->GetLastResult(light->GetLocation());
}

std::string filterText(vtkSMProxy* light, const char* method, const char* key = nullptr) {
  const char* text = nullptr;
  return filterReply(light, method, key).GetArgument(0, 0, &text) && text ? text : "(no reply)";
}

// One non-default setting: the property, its value (a number, or text when `text` is set) and what the
// filter then reports: GetParameterText(key) for the field table's rows, else its own getter.
struct Setting {
  const char* property;
  double number;
  const char* text;
  const char* key;
  const char* reported;
  const char* getter = "GetParameterText";
};
const Setting kSettings[] = {
    {"Radius", 7.5, nullptr, "radius", "7.5"},
    {"Offset", 0.25, nullptr, "offset", "0.25"},
    {"RayFamily", 2, nullptr, "rayFamily", "icosahedron-vertices"},
    {"Subdivision", 1, nullptr, "subdivision", "1"},
    {"AbsorptionEnabled", 1, nullptr, "absorptionEnabled", "1"},
    {"AbsorptionOpacity", 0, "4 0 0 500 0.7", "absorptionOpacity", "4 0 0 500 0.7"},
    {"Preset", 0, "ct-soft-tissue", nullptr, "ct-soft-tissue", "GetPreset"}, // the default is ct-bone
};
const bool kRequestHalo = false; // the default is on; its getter replies a bool

std::string reportedText(vtkSMProxy* light, const Setting& s) {
  return filterText(light, s.getter, s.key);
}

std::string getterCall(const Setting& s) {
  return std::string(s.getter) + (s.key ? std::string("(\"") + s.key + "\")" : std::string("()"));
}

// The property's value as text ("%g" for numbers).
std::string propertyText(vtkSMProxy* p, const Setting& s) {
  vtkSMPropertyHelper h(p, s.property);
  if (s.text) return std::string("'") + (h.GetAsString() ? h.GetAsString() : "") + "'";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", h.GetAsDouble());
  return buf;
}

bool propertyHolds(vtkSMProxy* p, const Setting& s) {
  vtkSMPropertyHelper h(p, s.property);
  return s.text ? h.GetAsString() && std::string(h.GetAsString()) == s.text : h.GetAsDouble() == s.number;
}

std::string valueText(const Setting& s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", s.number);
  return s.text ? std::string("'") + s.text + "'" : std::string(buf);
}

// Every setting on the proxy and on its filter (`when`: which proxy, for the lines).
void checkSettings(vtkSMProxy* light, const char* when) {
  for (const Setting& s : kSettings) {
    check(propertyHolds(light, s), std::string(when) + ": property " + s.property + " is " +
                                       propertyText(light, s) + ", expected " + valueText(s));
    const std::string got = reportedText(light, s);
    check(got == s.reported, std::string(when) + ": filter " + getterCall(s) + " is '" + got +
                                 "', expected '" + s.reported + "'");
  }
  const int property = vtkSMPropertyHelper(light, "RequestHalo").GetAsInt();
  check(property == kRequestHalo, std::string(when) + ": property RequestHalo is " +
                                      std::to_string(property) + ", expected " +
                                      std::to_string(kRequestHalo));
  bool halo = !kRequestHalo;
  const bool replied = filterReply(light, "GetRequestHalo").GetArgument(0, 0, &halo) != 0;
  check(replied && halo == kRequestHalo, std::string(when) + ": filter GetRequestHalo() is " +
                                             (replied ? std::to_string(halo) : "(no reply)") + ", expected " +
                                             std::to_string(kRequestHalo));
}

// The pipeline runs and its output carries the light (an RGB point array).
void checkOutput(vtkSMProxy* light, const char* when) {
  auto* source = vtkSMSourceProxy::SafeDownCast(light);
  source->UpdatePipeline();
  vtkPVDataInformation* info = source->GetDataInformation(0);
  vtkPVArrayInformation* a = info->GetArrayInformation("LAOLight", vtkDataObject::POINT);
  const int components = a ? a->GetNumberOfComponents() : 0;
  std::string range;
  for (int c = 0; c < components; ++c) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " [%.3g, %.3g]", a->GetComponentRange(c)[0], a->GetComponentRange(c)[1]);
    range += buf;
  }
  check(a && components == 3, std::string(when) +
                                  ": output has the point array LAOLight with 3 components (" +
                                  std::to_string(info->GetNumberOfPoints()) + " points, " +
                                  std::to_string(components) + " components," + range + ")");
}

// The checks, in a builtin session.
void run(vtkSMSession* session, const char* plugin, const char* state) {
  vtkNew<vtkSMParaViewPipelineController> controller;
  controller->InitializeSession(session);
  vtkSMSessionProxyManager* pxm = session->GetSessionProxyManager();

  check(pxm->HasDefinition("sources", "RTAnalyticSource"), "ParaView's proxies are defined (Wavelet)");
  check(!pxm->HasDefinition("filters", "LAOLight"), "LAOLight is not defined before the plugin is loaded");
  const bool loaded = vtkSMProxyManager::GetProxyManager()->GetPluginManager()->LoadLocalPlugin(plugin);
  check(loaded, std::string("the plugin loads: ") + plugin);
  check(pxm->HasDefinition("filters", "LAOLight"), "LAOLight is defined after loading the plugin");
  if (!loaded || !pxm->HasDefinition("filters", "LAOLight")) return;

  vtkSmartPointer<vtkSMProxy> wavelet, light;
  wavelet.TakeReference(pxm->NewProxy("sources", "RTAnalyticSource"));
  controller->InitializeProxy(wavelet);
  controller->RegisterPipelineProxy(wavelet, "Wavelet1");
  // Run, as the GUI has when a filter is added: the CT array's domain (SelectInputScalars) is filled from
  // the input's data information.
  vtkSMSourceProxy::SafeDownCast(wavelet)->UpdatePipeline();
  light.TakeReference(pxm->NewProxy("filters", "LAOLight"));
  check(light != nullptr, "an LAOLight proxy is made");
  controller->PreInitializeProxy(light);
  vtkSMPropertyHelper(light, "Input").Set(wavelet, 0);
  controller->PostInitializeProxy(light);
  light->UpdateVTKObjects();
  vtkObjectBase* filter = light->GetClientSideObject();
  check(filter && std::string(filter->GetClassName()) == "vtkLAOLightFilter",
        std::string("its server-side object is a vtkLAOLightFilter (") +
            (filter ? filter->GetClassName() : "none") + ")");
  // The values below must not be the defaults, or the round trip proves nothing.
  for (const Setting& s : kSettings)
    check(!propertyHolds(light, s) && reportedText(light, s) != s.reported,
          std::string("before setting: ") + s.property + " is " + propertyText(light, s) + ", not " +
              valueText(s) + " (filter '" + reportedText(light, s) + "')");

  for (const Setting& s : kSettings)
    if (s.text)
      vtkSMPropertyHelper(light, s.property).Set(s.text);
    else
      vtkSMPropertyHelper(light, s.property).Set(s.number);
  vtkSMPropertyHelper(light, "RequestHalo").Set(kRequestHalo);
  light->UpdateVTKObjects();
  controller->RegisterPipelineProxy(light, "LAOLight1");
  checkSettings(light, "set");
  checkOutput(light, "set");

  check(pxm->SaveXMLState(state), std::string("the state is saved: ") + state);
  controller->UnRegisterPipelineProxy(light);
  controller->UnRegisterPipelineProxy(wavelet);
  light = nullptr;
  wavelet = nullptr;
  check(pxm->GetNumberOfProxies("sources") == 0 && !pxm->FindProxy("sources", "filters", "LAOLight"),
        "the pipeline is removed (no proxies in 'sources')");

  pxm->LoadXMLState(state);
  vtkSMProxy* again = pxm->FindProxy("sources", "filters", "LAOLight");
  check(again != nullptr, "the loaded state has an LAOLight proxy");
  if (again) {
    vtkSMProxy* input = vtkSMPropertyHelper(again, "Input").GetAsProxy();
    check(input && std::string(input->GetXMLName()) == "RTAnalyticSource",
          "its input is the Wavelet (RTAnalyticSource)");
    checkSettings(again, "loaded");
    checkOutput(again, "loaded");
  }
}
} // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: LAOParaViewPluginState PLUGIN STATE.pvsm\n");
    return 2;
  }
  const char* plugin = argv[1];
  const char* state = argv[2];
  // The user's ParaView settings stay out of it, and ParaView sees none of our arguments (its logger wants
  // argv[argc] null).
  vtkInitializationHelper::SetLoadSettingsFilesDuringInitialization(false);
  char* paraviewArgv[] = {argv[0], nullptr};
  if (!vtkInitializationHelper::Initialize(1, paraviewArgv, vtkProcessModule::PROCESS_CLIENT)) {
    std::fprintf(stderr, "LAOParaViewPluginState: ParaView did not initialise\n");
    return 1;
  }
  {
    vtkNew<vtkSMSession> session; // builtin: client and server in this process
    vtkProcessModule::GetProcessModule()->RegisterSession(session);
    run(session, plugin, state);
    session->GetSessionProxyManager()->UnRegisterProxies();
    vtkProcessModule::GetProcessModule()->UnRegisterSession(session);
  }
  vtkInitializationHelper::Finalize();
  std::printf("%s\n", failures ? "FAIL" : "PASS");
  return failures ? 1 : 0;
}
