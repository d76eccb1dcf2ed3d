"""lptfoam.run"""
