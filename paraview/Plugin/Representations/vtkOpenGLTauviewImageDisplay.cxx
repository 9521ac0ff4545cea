#include "vtkOpenGLTauviewImageDisplay.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtk_glew.h"

#include <algorithm>

namespace
{
// The quad helper's vertex shader passes texCoord; the depth is the volume centre's.
const char* kFragmentShader = "//VTK::System::Dec\n"
                              "in vec2 texCoord;\n"
                              "uniform sampler2D source;\n"
                              "uniform float depth;\n"
                              "//VTK::Output::Dec\n"
                              "void main()\n"
                              "{\n"
                              "  gl_FragData[0] = texture(source, texCoord);\n"
                              "  gl_FragDepth = depth;\n"
                              "}\n";
}

vtkStandardNewMacro(vtkOpenGLTauviewImageDisplay);

vtkOpenGLTauviewImageDisplay::vtkOpenGLTauviewImageDisplay()
  : Texture(vtkTextureObject::New())
{
}

vtkOpenGLTauviewImageDisplay::~vtkOpenGLTauviewImageDisplay()
{
  delete this->Quad;
  this->Texture->Delete();
}

void vtkOpenGLTauviewImageDisplay::ReleaseGraphicsResources(vtkWindow* w)
{
  this->Texture->ReleaseGraphicsResources(w);
  if (this->Quad)
  {
    this->Quad->ReleaseGraphicsResources(w);
  }
}

void vtkOpenGLTauviewImageDisplay::Draw(
  vtkRenderer* ren, vtkVolume* vol, int x, int y, int width, int height, const unsigned char* rgba)
{
  auto* win = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!win || width <= 0 || height <= 0)
  {
    return;
  }
  vtkOpenGLState* state = win->GetState();
  const double* c = vol->GetCenter();
  ren->SetWorldPoint(c[0], c[1], c[2], 1.0);
  ren->WorldToDisplay();
  const float depth = static_cast<float>(std::min(1.0, std::max(0.0, ren->GetDisplayPoint()[2])));

  this->Texture->SetContext(win);
  this->Texture->SetMinificationFilter(vtkTextureObject::Nearest);
  this->Texture->SetMagnificationFilter(vtkTextureObject::Nearest);
  this->Texture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->Texture->SetWrapT(vtkTextureObject::ClampToEdge);
  this->Texture->Create2DFromRaw(width, height, 4, VTK_UNSIGNED_CHAR, const_cast<unsigned char*>(rgba));

  if (!this->Quad)
  {
    this->Quad = new vtkOpenGLQuadHelper(win, nullptr, kFragmentShader, "");
  }
  else
  {
    win->GetShaderCache()->ReadyShaderProgram(this->Quad->Program);
  }
  if (!this->Quad->Program || !this->Quad->Program->GetCompiled())
  {
    vtkErrorMacro("tauview: the image display shader did not compile");
    return;
  }

  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglViewport viewport(state);
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied "over"
  int W = 0, H = 0, vx = 0, vy = 0;
  ren->GetTiledSizeAndOrigin(&W, &H, &vx, &vy);
  state->vtkglViewport(vx + x, vy + y, width, height);

  this->Texture->Activate();
  this->Quad->Program->SetUniformi("source", this->Texture->GetTextureUnit());
  this->Quad->Program->SetUniformf("depth", depth);
  this->Quad->Render();
  this->Texture->Deactivate();
}
