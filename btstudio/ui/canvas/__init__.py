"""The tree canvas: a QGraphicsScene that follows a TreeDocument, and its view."""
