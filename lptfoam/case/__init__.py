"""lptfoam.case"""
