"""btstudio: author fish behaviour as behaviour trees and debug it in a live 3D aquarium."""

__version__ = "0.1.0"
