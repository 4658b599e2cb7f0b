# widgets: Qt Widgets and Qt Charts views and editors; no VTK headers.
# The data side of the charts (Qt Core only), so `reloki bench` measures the
# decimation without linking Widgets or Charts.
add_subdirectory(chartdata)

add_library(reloki_widgets STATIC
  ArrayPairsModel.h ArrayPairsModel.cpp
  ArrayPairsTable.h ArrayPairsTable.cpp
  FoxgloveDialog.h FoxgloveDialog.cpp
  AwayText.h AwayText.cpp
  SwarmPlacement.h SwarmPlacement.cpp
  NeighbourSelection.h NeighbourSelection.cpp
  NeighbourTableModel.h NeighbourTableModel.cpp
  NeighbourTable.h NeighbourTable.cpp
  ColourChipDelegate.h ColourChipDelegate.cpp
  TimeChartView.h TimeChartView.cpp
  TraceItem.h TraceItem.cpp
  TraceSeries.h TraceSeries.cpp
  ReadableAxis.h ReadableAxis.cpp
  TimeAxisItem.h TimeAxisItem.cpp
  TableStyle.h
  RollingWindow.h RollingWindow.cpp
  ElidedLabel.h ElidedLabel.cpp
  HelpDialogs.h HelpDialogs.cpp
  FlowLayout.h FlowLayout.cpp
  Background.h
  ViewExport.h ViewExport.cpp
  WindowLayout.h WindowLayout.cpp
  PairPhaseChart.h PairPhaseChart.cpp
  TimePlot.h TimePlot.cpp
  RangePlot.h RangePlot.cpp
  RatePlot.h RatePlot.cpp
  RangeRateChart.h RangeRateChart.cpp
  MaskedRowsView.h MaskedRowsView.cpp
  BoardHealthView.h BoardHealthView.cpp
  BoardConformanceDialog.h BoardConformanceDialog.cpp
  LogPanel.h LogPanel.cpp
  MessageInspector.h MessageInspector.cpp
  ConfigDocument.h ConfigDocument.cpp
  ConfigEditCommand.h ConfigEditCommand.cpp
  ConfigTreeModel.h ConfigTreeModel.cpp
  ConfigFilterModel.h ConfigFilterModel.cpp
  ConfigValueDelegate.h ConfigValueDelegate.cpp
  ConfigDiffDialog.h ConfigDiffDialog.cpp
  ConfigEditor.h ConfigEditor.cpp
  GeometryEditor.h GeometryEditor.cpp
  WhatIfView.h WhatIfView.cpp
  WizardParts.h WizardParts.cpp
  CalibrationWizard.h CalibrationWizard.cpp
  SweepWizard.h SweepWizard.cpp
  CovarianceHeatmap.h CovarianceHeatmap.cpp
  CovarianceMapView.h CovarianceMapView.cpp
  RecordingController.h RecordingController.cpp
  ReplayController.h ReplayController.cpp
  ReplayTimeline.h ReplayTimeline.cpp
  StationColours.h StationColours.cpp
  BoardNames.h BoardNames.cpp
  ConnectionsPanel.h ConnectionsPanel.cpp
  LinkCounters.h LinkCounters.cpp
)
add_library(reloki::widgets ALIAS reloki_widgets)
target_include_directories(reloki_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reloki_widgets PUBLIC reloki::chart_data reloki::model reloki::device reloki::services Qt6::Widgets Qt6::Charts)
reloki_qt_defaults(reloki_widgets)
