"""ui layer."""
import OpenGL

OpenGL.ERROR_CHECKING = False  # no glGetError after every call (PyOpenGL's advice for speed); set before OpenGL.GL loads
