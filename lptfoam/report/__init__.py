"""lptfoam.report"""
