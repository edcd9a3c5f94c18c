"""Pictures (maps, flows, study plots): the only importer of matplotlib.

Each module draws one kind of figure to a PNG file; the Agg backend is forced
so that nothing ever needs a display.
"""
import matplotlib

matplotlib.use("Agg")
