/**
 * @class   vtkRadiosityRepresentation
 * @brief   ParaView's Surface representation for radiosity: unlit, colours as they are.
 *
 * A radiosity is the light leaving each surface: shading it again with the
 * view's headlight darkens it (the red and green walls come out maroon and
 * olive). This representation is the Surface representation
 * (vtkGeometryRepresentationWithFaces) with lighting off: ambient 1,
 * diffuse 0, specular 0, whatever the panel's Ambient, Diffuse and Specular
 * say, and with the mapper's default colour mode: unsigned char RGB arrays
 * (RadiosityColor, the filter's tone-mapped sRGB bytes) are drawn as they
 * are, other arrays (Radiosity in W/m^2) through the colour map, whatever
 * Map Scalars says. The plugin XML names it "Radiosity Surface" and makes
 * it the default representation of Hemisphere Radiosity's first output.
 */
#ifndef vtkRadiosityRepresentation_h
#define vtkRadiosityRepresentation_h

#include "HemiRadRepresentationModule.h"
#include "vtkGeometryRepresentationWithFaces.h"

class HEMIRADREPRESENTATION_EXPORT vtkRadiosityRepresentation
    : public vtkGeometryRepresentationWithFaces {
 public:
  static vtkRadiosityRepresentation* New();
  vtkTypeMacro(vtkRadiosityRepresentation, vtkGeometryRepresentationWithFaces);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Ignored: unsigned char colours are always shown as they are, other
  /// arrays always mapped.
  void SetMapScalars(int) override;

  vtkRadiosityRepresentation(const vtkRadiosityRepresentation&) = delete;
  void operator=(const vtkRadiosityRepresentation&) = delete;

 protected:
  vtkRadiosityRepresentation();
  ~vtkRadiosityRepresentation() override = default;
  /// The superclass's, then lighting off and the default colour mode.
  void UpdateColoringParameters() override;

 private:
  void Unlit();
};

#endif
