#include "LAOCore/VolumeProperty.h"

#include "LAOCore/Error.h"

namespace lao {

void VolumeProperty::validate() const {
  color.validate("VolumeProperty colorTransfer");
  scalarOpacity.validate("VolumeProperty scalarOpacity", 0.0, 1.0);
  const double coeffs[] = {ambient, diffuse, specular};
  const char* names[] = {"ambient", "diffuse", "specular"};
  for (int i = 0; i < 3; ++i)
    if (!(coeffs[i] >= 0.0 && coeffs[i] <= 10.0))
      throw Error(cat("VolumeProperty ", names[i], " = ", coeffs[i], ", expected [0, 10]"));
  if (!(specularPower >= 0.0 && specularPower <= 1000.0))
    throw Error(cat("VolumeProperty specularPower = ", specularPower, ", expected [0, 1000]"));
}

AttributeMap VolumeProperty::toAttributes() const {
  return {{"name", name},
          {"colorTransfer", formatColorFunction(color)},
          {"scalarOpacity", formatScalarFunction(scalarOpacity)},
          {"shade", shade ? "1" : "0"},
          {"ambient", formatDouble(ambient)},
          {"diffuse", formatDouble(diffuse)},
          {"specular", formatDouble(specular)},
          {"specularPower", formatDouble(specularPower)}};
}

VolumeProperty VolumeProperty::fromAttributes(const AttributeMap& m) {
  VolumeProperty p;
  auto get = [&](const char* k) -> const std::string* {
    const auto it = m.find(k);
    return it == m.end() ? nullptr : &it->second;
  };
  if (auto v = get("name")) p.name = *v;
  p.color = parseColorFunction(requireAttribute(m, "colorTransfer", "VolumeProperty"),
                               "VolumeProperty colorTransfer");
  p.scalarOpacity = parseScalarFunction(requireAttribute(m, "scalarOpacity", "VolumeProperty"),
                                        "VolumeProperty scalarOpacity");
  if (auto v = get("shade")) p.shade = parseBool(*v, "VolumeProperty shade");
  if (auto v = get("ambient")) p.ambient = parseDouble(*v, "VolumeProperty ambient");
  if (auto v = get("diffuse")) p.diffuse = parseDouble(*v, "VolumeProperty diffuse");
  if (auto v = get("specular")) p.specular = parseDouble(*v, "VolumeProperty specular");
  if (auto v = get("specularPower")) p.specularPower = parseDouble(*v, "VolumeProperty specularPower");
  p.validate();
  return p;
}

bool VolumeProperty::operator==(const VolumeProperty& o) const {
  return name == o.name && color == o.color && scalarOpacity == o.scalarOpacity && shade == o.shade &&
         ambient == o.ambient && diffuse == o.diffuse && specular == o.specular &&
         specularPower == o.specularPower;
}

} // namespace lao
