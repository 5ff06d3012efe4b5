#include "vtkRadiosityRepresentation.h"

#include "vtkMapper.h"
#include "vtkObjectFactory.h"
#include "vtkProperty.h"

vtkStandardNewMacro(vtkRadiosityRepresentation);

vtkRadiosityRepresentation::vtkRadiosityRepresentation() { this->Unlit(); }

void vtkRadiosityRepresentation::SetMapScalars(int) { this->Unlit(); }

void vtkRadiosityRepresentation::UpdateColoringParameters() {
  this->Superclass::UpdateColoringParameters();
  this->Unlit();
}

void vtkRadiosityRepresentation::Unlit() {
  // Radiosity is the exitance itself: the colour is the pixel.
  for (vtkProperty* p : {this->Property, this->BackfaceProperty}) {
    if (!p) continue;
    p->SetAmbient(1.0);
    p->SetDiffuse(0.0);
    p->SetSpecular(0.0);
  }
  // Default colour mode: unsigned char scalars as colours, others mapped.
  for (vtkMapper* m :
       {this->Mapper, this->LODMapper, this->BackfaceMapper, this->LODBackfaceMapper})
    if (m) m->SetColorModeToDefault();
}

void vtkRadiosityRepresentation::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Unlit: ambient 1, diffuse 0, unsigned char colours as they are\n";
}
