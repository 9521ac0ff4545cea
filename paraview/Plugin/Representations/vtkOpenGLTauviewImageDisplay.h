/**
 * @class vtkOpenGLTauviewImageDisplay
 * @brief Draws tauview's premultiplied RGBA image into the render window at a depth.
 *
 * As vtkOpenGLRayCastImageDisplayHelper does for VTK's CPU ray-cast mapper (blend ONE,
 * ONE_MINUS_SRC_ALPHA, depth writes off, depth tested at the volume's centre), but texel for
 * pixel: that helper maps texel centres onto the quad's edges, which stretches an image by
 * n/(n-1) and blurs it through linear filtering. Here the image fills a glViewport of exactly
 * its pixel rectangle with nearest filtering, so every ray lands on its own pixel.
 */
#ifndef vtkOpenGLTauviewImageDisplay_h
#define vtkOpenGLTauviewImageDisplay_h

#include "TauviewVolumeRepresentationsModule.h"  // for export macro
#include "vtkObject.h"

class vtkOpenGLQuadHelper;
class vtkRenderer;
class vtkTextureObject;
class vtkVolume;
class vtkWindow;

class TAUVIEWVOLUMEREPRESENTATIONS_EXPORT vtkOpenGLTauviewImageDisplay : public vtkObject
{
public:
  static vtkOpenGLTauviewImageDisplay* New();
  vtkTypeMacro(vtkOpenGLTauviewImageDisplay, vtkObject);

  /// Draws width x height premultiplied RGBA8 pixels (row 0 at the bottom) at pixel (x, y) of
  /// the renderer's tiled viewport, at the depth of the volume's centre.
  void Draw(vtkRenderer* ren, vtkVolume* vol, int x, int y, int width, int height, const unsigned char* rgba);
  void ReleaseGraphicsResources(vtkWindow* w);

protected:
  vtkOpenGLTauviewImageDisplay();
  ~vtkOpenGLTauviewImageDisplay() override;

private:
  vtkOpenGLTauviewImageDisplay(const vtkOpenGLTauviewImageDisplay&) = delete;
  void operator=(const vtkOpenGLTauviewImageDisplay&) = delete;

  vtkTextureObject* Texture;
  vtkOpenGLQuadHelper* Quad = nullptr;
};

#endif
