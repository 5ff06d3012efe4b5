// The GUI part of the plugin: a Cornell box solved by Hemisphere Radiosity
// is first looked at from its open front (the data set's camera direction),
// as --render shows it, instead of ParaView's default +Z view of the
// outside of its back wall. Other meshes keep ParaView's camera.
#ifndef pqHemiRadCamera_h
#define pqHemiRadCamera_h

#include <QObject>

class pqRepresentation;
class pqView;

class pqHemiRadCamera : public QObject {
  Q_OBJECT
 public:
  explicit pqHemiRadCamera(QObject* parent = nullptr);
  ~pqHemiRadCamera() override = default;
  void startup();
  void shutdown() {}

 private Q_SLOTS:
  void watch(pqView* view);
  /// A new display of a HemisphereRadiosity whose input is a CornellBox in
  /// a render view: the view's camera direction, up and angle become the
  /// Cornell data set's (a reset camera keeps them, refitting the distance).
  void onRepresentationAdded(pqRepresentation* representation);
};

#endif
