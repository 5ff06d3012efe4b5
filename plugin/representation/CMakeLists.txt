# HemiRad::Representation: the plugin's "Radiosity Surface" representation
# (ParaView's Surface, unlit, unsigned char colours shown as they are).
vtk_module_add_module(HemiRad::Representation
  CLASSES
    vtkRadiosityRepresentation)
